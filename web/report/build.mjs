// Bundles the report page into OUTDIR/report.js (one IIFE: three.js, uPlot, the page) and
// OUTDIR/report.css. Run by crates/report/build.rs, or by hand: `npm run build` (into dist/).
import * as esbuild from 'esbuild';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';

const out = process.argv[2] ?? 'dist';
mkdirSync(out, { recursive: true });
const common = { bundle: true, minify: true, legalComments: 'eof', logLevel: 'warning' };
await esbuild.build({
  ...common,
  entryPoints: ['src/main.js'],
  format: 'iife',
  target: 'es2020',
  outfile: join(out, 'report.js'),
});
await esbuild.build({
  ...common,
  entryPoints: ['src/style.css'],
  outfile: join(out, 'report.css'),
});
