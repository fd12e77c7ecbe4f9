// The sentences written in the page's modules: string literals of web/*.js (not the generated
// web/app.js, not the wasm glue in web/pkg*) that read as words to a person, two or more words
// of letters separated by spaces. The page's words come from Rust (crate/web, crate/physics-web);
// a module may only place them. Used by sentences.test.mjs and, as a count, by hand:
//   node tests/e2e/sentences.mjs [DIR]   lists each literal of DIR/*.js (web/) as file:line: text
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const WEB = path.join(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'web');

/** The string literals of `source` (its template literals' text between `${…}`), each as
 * `{ line, text }`, comments and regular expressions skipped. */
export function literals(source) {
  const out = [];
  let i = 0;
  let line = 1;
  let last = ''; // the last significant character, to tell a regex from a division
  const braces = []; // for each open `{`: true when it opened a template's `${`
  const advance = (ch) => {
    if (ch === '\n') line += 1;
  };
  const quoted = (q) => {
    const start = line;
    let text = '';
    i += 1;
    while (i < source.length && source[i] !== q) {
      if (source[i] === '\\') {
        text += source[i + 1];
        i += 2;
        continue;
      }
      advance(source[i]);
      text += source[i];
      i += 1;
    }
    i += 1;
    out.push({ line: start, text });
  };
  // A template's text from i (just after '`' or '}') to its end or its next '${'.
  const template = () => {
    const start = line;
    let text = '';
    while (i < source.length) {
      const ch = source[i];
      if (ch === '\\') {
        text += source[i + 1];
        i += 2;
        continue;
      }
      if (ch === '`') {
        i += 1;
        break;
      }
      if (ch === '$' && source[i + 1] === '{') {
        i += 2;
        braces.push(true);
        text += ' ';
        break;
      }
      advance(ch);
      text += ch;
      i += 1;
    }
    out.push({ line: start, text });
  };
  while (i < source.length) {
    const ch = source[i];
    const next = source[i + 1];
    if (ch === '/' && next === '/') {
      while (i < source.length && source[i] !== '\n') i += 1;
    } else if (ch === '/' && next === '*') {
      const end = source.indexOf('*/', i + 2);
      for (const c of source.slice(i, end + 2)) advance(c);
      i = end + 2;
    } else if (ch === '/' && (last === '' || '(,=:[!&|?{};+-*%<>~^'.includes(last) || /\breturn$/.test(source.slice(0, i).trimEnd()))) {
      i += 1;
      let klass = false;
      while (i < source.length && (klass || source[i] !== '/')) {
        if (source[i] === '\\') i += 1;
        else if (source[i] === '[') klass = true;
        else if (source[i] === ']') klass = false;
        i += 1;
      }
      i += 1;
      last = 'x';
    } else if (ch === "'" || ch === '"') {
      quoted(ch);
      last = 'x';
    } else if (ch === '`') {
      i += 1;
      template();
      last = braces.at(-1) === true && source[i - 1] === '{' ? '{' : 'x';
    } else if (ch === '{') {
      braces.push(false);
      last = ch;
      i += 1;
    } else if (ch === '}') {
      i += 1;
      if (braces.pop() === true) {
        template();
        last = 'x';
      } else last = ch;
    } else {
      advance(ch);
      if (!/\s/.test(ch)) last = ch;
      i += 1;
    }
  }
  return out;
}

/** Whether a literal reads as words to a person: two or more words of letters, separated by
 * spaces, and not a list of CSS classes, a selector or a font. */
export function isSentence(text) {
  const t = text.trim();
  if (!/[A-Za-z]{2,}[^\S\n]+[A-Za-z(]/.test(t)) return false;
  // Lower-case names with a hyphenated one among them: a list of CSS classes ('field
  // total-mass'), while 'right foot' is words.
  if (/^[a-z0-9-]+(\s+[a-z0-9-]+)+$/.test(t) && /[a-z]-[a-z]/.test(t)) return false;
  if (/^[#.[:]|[>~]\s|\bpx\b|sans-serif|monospace/.test(t)) return false;
  return true;
}

/** Every sentence literal of web/*.js: `{ file, line, text }`. */
export function sentences(dir = WEB) {
  const files = fs.readdirSync(dir).filter((f) => f.endsWith('.js') && f !== 'app.js');
  return files.flatMap((file) =>
    literals(fs.readFileSync(path.join(dir, file), 'utf8'))
      .filter(({ text }) => isSentence(text))
      .map(({ line, text }) => ({ file, line, text: text.trim() })),
  );
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const found = sentences(process.argv[2]);
  for (const { file, line, text } of found) console.log(`${file}:${line}: ${text}`);
  console.log(`${found.length} sentence literals`);
}
