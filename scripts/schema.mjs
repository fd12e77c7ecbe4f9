// The core's schema of the plan (`plan_schema()`, crate/src/plan/schema.rs: the groups, each
// field's name, unit, kind, enum values, default and limits), read from the module just built
// and written to web/schema.json (git-ignored), which the page's script bundles (web/settings.js).
// Run by scripts/build-web.sh after the module's build. The page thus builds its forms without
// a call into the module: that first call also compiled its serialiser, during the first view
// (docs/engineering.md, First drawn walk). The e2e tests check the forms
// against the module's own plan_schema().
import fs from 'node:fs';
import { initSync, plan_schema } from '../web/pkg/zmpwalk.js';

initSync({ module: fs.readFileSync(new URL('../web/pkg/zmpwalk_bg.wasm', import.meta.url)) });
fs.writeFileSync(new URL('../web/schema.json', import.meta.url), JSON.stringify(plan_schema()));
