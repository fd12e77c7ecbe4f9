// The page as a person sees it, for looking at after a page change (the tests assert; these are
// to look at): at 390, 1280 and 1440 px wide, the first screen, a field error, a footprint during
// a drag, the physics replay after Simulate, a refused import and the whole page, into
// test-output/screenshots/. Needs the page built (scripts/build-web.sh).
//   node scripts/screenshots.mjs [WIDTH,WIDTH,...]
import fs from 'node:fs/promises';
import path from 'node:path';
import { ROOT, launchChromium, serveWeb } from '../tests/e2e/harness.mjs';

const widths = (process.argv[2] ?? '390,1280,1440').split(',').map(Number);
const out = path.join(ROOT, 'test-output', 'screenshots');
await fs.mkdir(out, { recursive: true });
const { server, origin } = await serveWeb();
const browser = await launchChromium();
try {
  for (const width of widths) {
    const ctx = await browser.newContext({ viewport: { width, height: width < 500 ? 844 : 800 } });
    const p = await ctx.newPage();
    p.on('pageerror', (e) => console.error(`${width} px: ${e.message}`));
    const shot = (name) => p.screenshot({ path: path.join(out, `${name}-${width}.png`) });
    await p.goto(`${origin}/`);
    await p.waitForSelector('body[data-ready="true"]');
    await shot('first-screen');
    await p.fill('#set-robot-thigh_m', '-0.1');
    await p.waitForSelector('#error:not([hidden])');
    await shot('field-error');
    await p.fill('#set-robot-thigh_m', '0.1');
    await p.waitForSelector('#error[hidden]', { state: 'attached' });
    await p.locator('#editor').scrollIntoViewIfNeeded();
    const [x, y] = await p.evaluate(() => window.playground.clientPoint(0.1, 0.04));
    await p.mouse.move(x, y);
    await p.mouse.down();
    await p.mouse.move(x + 30, y + 40, { steps: 5 });
    await shot('drag');
    await p.mouse.up();
    await p.click('#undo');
    await p.locator('#sim-run').scrollIntoViewIfNeeded();
    await p.click('#sim-run');
    await p.waitForSelector('#sim-verdict[data-verdict]:not([data-verdict=""])', { timeout: 120_000 });
    await shot('simulated');
    await p.setInputFiles('#import', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"robot": {"thigh_m": -1}}') });
    await p.waitForSelector('#status.bad:not([hidden])');
    await shot('refused-import');
    await p.screenshot({ path: path.join(out, `full-${width}.png`), fullPage: true });
    await ctx.close();
  }
} finally {
  await browser.close();
  server.close();
}
console.log(`wrote ${widths.length * 6} screenshots into ${path.relative(ROOT, out)}/`);
