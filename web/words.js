// The page's own words, from the planner module (`page_texts()`, crate/web/src/lib.rs): a group
// per module that shows them. A text with `{name}` in it is a template; `fill` puts in the
// values the page has there (a count, a time it measured, a name, a message of the core's).
import { page_texts } from './pkg/zmpwalk.js';

let texts;

/** The texts of `group` (`words('sim').cancelled`). */
export const words = (group) => (texts ??= page_texts())[group];

/** `template` with each `{name}` replaced by `values[name]`. */
export const fill = (template, values) => template.replace(/\{(\w+)\}/g, (_, name) => String(values[name]));
