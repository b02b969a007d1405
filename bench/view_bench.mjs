// Speed of formation view's page in headless Chromium (docs/performance.md, "The viewer"):
//  1. a frame at 1,000 robots with trails, while the run plays (the trails grow by one
//     state a frame), while zooming (the trails moved) and after a zoom rests (every
//     trail drawn again);
//  2. the first frame of a page at the 25 MB cap, from navigation start.
// Medians over repeated runs, in one process. Needs scripts/setup-browser-tests.sh.
//   node bench/view_bench.mjs [BUILD_DIR]        (default: build)
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const top = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const build = path.resolve(top, process.argv[2] || 'build');
const formation = path.join(build, 'formation');
const { chromium } = await import(path.join(top, 'tests/view/node_modules/playwright-core/index.mjs'));
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'formation-view-bench-'));
const sh = (...a) => execFileSync(formation, a, { stdio: ['ignore', 'pipe', 'inherit'] }).toString().trim();
const median = v => { const s = [...v].sort((a, b) => a - b); return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2; };

// worlds/crowd.yaml: 1,000 robots among 100 discs, 30 s, every state recorded every 0.1 s
// (300 states), and the same run recorded every step, decimated to the 25 MB cap.
sh('run', path.join(top, 'worlds/crowd.yaml'), '--out', path.join(work, 'crowd'), '--quiet', '--set', 'record.every=10');
console.log(sh('view', path.join(work, 'crowd'), '-o', path.join(work, 'crowd.html')));
sh('run', path.join(top, 'worlds/crowd.yaml'), '--out', path.join(work, 'crowd_all'), '--quiet', '--set', 'record.every=1');
console.log(sh('view', path.join(work, 'crowd_all'), '-o', path.join(work, 'cap.html'), '--max-size', '25'));

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox'] });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 }, deviceScaleFactor: 1 });
  await page.goto('file://' + path.join(work, 'crowd.html'));
  await page.waitForFunction(() => window.formationView && window.formationView.ready);
  // Each frame is timed inside the page, from the draw call until one of its pixels can be
  // read back, so the canvas's deferred raster work counts too.
  //  - play: every kept state in turn, as the run plays (300 frames);
  //  - zoom: a zoom as the wheel or +/- makes it: the trails drawn before it, moved and scaled;
  //  - view: once the view rests (and after setView): the static layer and every trail drawn again.
  const timed = (kind, frames) => page.evaluate(([kind, frames]) => {
    const v = window.formationView, out = [];
    const probe = document.querySelector('.panel canvas').getContext('2d');
    if (kind === 'play') v.seek(0);
    for (let k = 1; k <= frames; k++) {
      const w = v.view(), t0 = performance.now();
      if (kind === 'play') v.seek((k / frames) * v.end);
      else if (kind === 'zoom') v.zoom(k % 2 ? 1.05 : 1 / 1.05);
      else v.setView(w.cx - 30 - k * 0.1, w.cy - 20, w.cx + 30, w.cy + 20);
      probe.getImageData(0, 0, 1, 1);
      out.push(performance.now() - t0);
    }
    return out;
  }, [kind, frames]);
  const playing = await timed('play', 300);
  const zooming = await timed('zoom', 20);
  const redrawn = await timed('view', 20);
  await page.close();
  const size = fs.statSync(path.join(work, 'cap.html')).size;
  const loads = [];
  for (let k = 0; k < 5; k++) {
    const p = await browser.newPage({ viewport: { width: 1280, height: 1000 }, deviceScaleFactor: 1 });
    await p.goto('file://' + path.join(work, 'cap.html'));
    await p.waitForFunction(() => window.formationView && window.formationView.stats().first_frame_ms !== null, null, { timeout: 60000 });
    loads.push(await p.evaluate(() => window.formationView.stats().first_frame_ms));
    await p.close();
  }
  const version = browser.version();
  console.log(JSON.stringify({
    chromium: version,
    frame_playing_ms: { median: median(playing), p90: [...playing].sort((a, b) => a - b)[Math.floor(playing.length * 0.9)], frames: playing.length },
    frame_while_zooming_ms: { median: median(zooming), frames: zooming.length },
    frame_after_zoom_ms: { median: median(redrawn), frames: redrawn.length },
    first_frame_ms: { median: median(loads), all: loads, page_mb: size / 1e6 }
  }, null, 2));
} finally {
  await browser.close();
  fs.rmSync(work, { recursive: true, force: true });
}
