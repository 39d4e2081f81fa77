// Drives optctl's animation.html in headless Chromium (Debian's /usr/bin/chromium, WebGL
// through SwiftShader): no console error, a canvas that is not blank, and after scrubbing to
// t = 5 s the page's joint angles equal trajectory.csv's row at t = 5 s to the page's f32
// precision. Writes a screenshot.
//
//   node tests/browser/animation.mjs RUN_DIR/animation.html RUN_DIR/trajectory.csv OUT.png
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [html, csv, shot] = process.argv.slice(2);
if (!shot) {
  console.error('usage: animation.mjs ANIMATION.html TRAJECTORY.csv SCREENSHOT.png');
  process.exit(2);
}
const T = 5.0;
const fail = (msg) => { console.error(`FAIL: ${msg}`); process.exitCode = 1; };

// trajectory.csv: t, then n q's (n from the V column: t, 5 n joint columns, V).
const lines = fs.readFileSync(csv, 'utf8').trim().split('\n');
const header = lines[0].split(',');
const n = (header.indexOf('V') - 1) / 5;
const row = lines.slice(1).map((l) => l.split(',').map(Number)).find((r) => Math.abs(r[0] - T) < 1e-9);
if (!Number.isInteger(n) || n < 1 || !row) throw new Error(`${csv}: no V column or no row at t = ${T}`);
const qCsv = row.slice(1, 1 + n);

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'optctl-chromium-'));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1400, height: 800 },
  args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'],
});
try {
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  const requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!/^(file|blob|data):/.test(r.url())) requests.push(r.url()); });
  await page.goto(pathToFileURL(path.resolve(html)).href);
  await page.waitForFunction(() => window.optctl && window.optctl.ready, null, { timeout: 60000 });

  const t = await page.evaluate((t) => window.optctl.seek(t), T);
  const qPage = await page.evaluate(() => window.optctl.jointAngles());
  await page.waitForTimeout(200);
  if (Math.abs(t - T) > 1e-9) fail(`seek(${T}) went to t = ${t}`);
  let worst = 0;
  qCsv.forEach((q, i) => {
    // f32 storage: relative rounding 2^-24, so 1e-6 relative to max(1, |q|) bounds it.
    const err = Math.abs(qPage[i] - q) / Math.max(1, Math.abs(q));
    worst = Math.max(worst, err);
  });
  if (qPage.length !== n || !(worst < 1e-6)) {
    fail(`joint angles at t = ${T}: page ${JSON.stringify(qPage)} vs trajectory.csv ${JSON.stringify(qCsv)}`);
  }

  // The 3D view's pixels, from a screenshot of its canvas decoded in the page.
  const canvas = page.locator('#view canvas');
  const png = await canvas.screenshot();
  const stats = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let s = 0, s2 = 0;
    const colors = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const g = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      s += g; s2 += g * g;
      colors.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
    }
    const m = d.length / 4;
    return { w: c.width, h: c.height, std: Math.sqrt(s2 / m - (s / m) ** 2), colors: colors.size };
  }, png.toString('base64'));
  if (!(stats.std > 8 && stats.colors > 50)) fail(`the 3D view looks blank: ${JSON.stringify(stats)}`);
  await page.screenshot({ path: shot });
  if (errors.length) fail(`console errors:\n  ${errors.join('\n  ')}`);
  if (requests.length) fail(`network requests: ${requests.join(', ')}`);
  console.log(`animation.html: t = ${t} s, max relative joint-angle deviation ${worst.toExponential(2)}, ` +
    `3D view ${stats.w}x${stats.h} gray std ${stats.std.toFixed(1)}, ${stats.colors} colors; ` +
    `${errors.length} console errors; screenshot ${shot}`);
} finally {
  await context.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
