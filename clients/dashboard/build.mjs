// Bundles the dashboard into dist/: index.html, assets/main.js, assets/style.css (Leaflet's and
// uPlot's CSS, then ours) and the few images Leaflet's CSS names. Nothing is fetched at run time.
import { build } from 'esbuild';
import { copyFile, mkdir, rm } from 'node:fs/promises';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = dirname(fileURLToPath(import.meta.url));
const dist = join(root, 'dist');
const dev = process.argv.includes('--dev');

await rm(dist, { recursive: true, force: true });
await mkdir(join(dist, 'assets'), { recursive: true });
await build({
  absWorkingDir: root,
  entryPoints: ['src/main.js', 'src/style.css'],
  outdir: 'dist/assets',
  bundle: true,
  format: 'esm',
  target: ['es2020'],
  minify: !dev,
  sourcemap: true,
  loader: { '.png': 'file', '.svg': 'file' },
  assetNames: '[name]-[hash]',
  logLevel: 'warning',
});
await copyFile(join(root, 'index.html'), join(dist, 'index.html'));
console.log(`built ${dist}`);
