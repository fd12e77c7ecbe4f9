// No sentence the page shows is written in web/*.js: its words come from Rust (the planner
// module's page_texts() and the other texts functions of crate/web/src/lib.rs, the physics
// module's answers), the page's modules only place them (sentences.mjs says what counts as a
// sentence literal). Run by `node --test tests/e2e/`; it reads the sources, no browser.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { isSentence, literals, sentences } from './sentences.mjs';

// Programming errors, not the page's words: a column or a track the code asks the core's
// arrays for and that they do not have (a mismatch of the page's modules and its wasm module).
const INTERNAL = new Set([
  'adapter.js: the joint table has no column',
  'adapter.js: no track named',
  'sim.js: sim.csv has no column',
]);

test('no sentence literal in the page modules: their words come from Rust', () => {
  const found = sentences().map(({ file, line, text }) => ({ where: `${file}:${line}`, key: `${file}: ${text}` }));
  const written = found.filter(({ key }) => !INTERNAL.has(key)).map(({ where, key }) => `${where} ${key}`);
  assert.deepEqual(written, []);
  // The allowed ones are still there (else this list is stale and should shrink).
  assert.equal(found.length, INTERNAL.size);
});

test('the sentence scan finds the literals it is meant to, and skips code', () => {
  const source = [
    "const a = 'Download plan.json'; // 'a comment, not code'",
    'const b = `Simulated ${n} physics steps in ${s} s.`;',
    "/* 'a block comment' */ el.className = 'field total-mass';",
    "const r = /a b c/g; const q = x / 2 / 'two words';",
  ].join('\n');
  const texts = literals(source).map((l) => l.text).filter(isSentence).map((t) => t.trim());
  assert.deepEqual(texts, ['Download plan.json', 'physics steps in', 'two words']);
});
