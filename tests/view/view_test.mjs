// formation view's page in a real browser: Debian's Chromium, headless, driven by
// playwright-core. Each check prints PASS or FAIL; any FAIL exits 1. Without Chromium or
// playwright-core the test reports itself skipped (exit 77), unless
// FORMATION_REQUIRE_BROWSER=1, when that is a failure.
//   node view_test.mjs FORMATION_BINARY WORLDS_DIR WORK_DIR
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { decodePng } from './png.mjs';

const [formation, worlds, work] = process.argv.slice(2);
const chromiumPath = process.env.FORMATION_CHROMIUM || '/usr/bin/chromium';
const require = process.env.FORMATION_REQUIRE_BROWSER === '1';
function skip(why) {
  console.log((require ? 'FAIL' : 'SKIP') + ': ' + why);
  process.exit(require ? 1 : 77);
}
if (!fs.existsSync(chromiumPath)) skip('no Chromium at ' + chromiumPath + ' (apt-get install chromium; scripts/setup-browser-tests.sh)');
let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  skip('no playwright-core (npm ci --prefix tests/view; scripts/setup-browser-tests.sh): ' + e.message);
}

fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const sh = (...args) => execFileSync(formation, args, { stdio: ['ignore', 'pipe', 'inherit'] }).toString();
function runAndView(world, name, extra = []) {
  try { sh('run', path.join(worlds, world), '--out', path.join(work, name), '--quiet', '--force'); } catch (e) { if (e.status !== 1) throw e; }
  sh('view', path.join(work, name), '-o', path.join(work, name + '.html'), '--force', '--quiet', ...extra);
  return path.join(work, name + '.html');
}
function csv(file) {
  const [head, ...rows] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const cols = head.split(',');
  return rows.map(r => Object.fromEntries(r.split(',').map((v, k) => [cols[k], v])));
}

let failures = 0;
function check(name, ok, detail) {
  console.log((ok ? 'PASS ' : 'FAIL ') + name + (ok || detail === undefined ? '' : ': ' + detail));
  if (!ok) failures++;
}

const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: ['--no-sandbox'] });
async function open(file) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 }, deviceScaleFactor: 1 });
  const url = 'file://' + path.resolve(file);
  const requests = [], errors = [];
  page.on('request', r => requests.push(r.url()));
  page.on('console', m => { if (m.type() === 'error' || m.type() === 'warning') errors.push(m.type() + ': ' + m.text()); });
  page.on('pageerror', e => errors.push('page error: ' + e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.formationView && window.formationView.ready);
  return { page, url, requests, errors };
}
const colourNear = (got, want, tol = 60) => Math.abs(got[0] - want[0]) + Math.abs(got[1] - want[1]) + Math.abs(got[2] - want[2]) <= tol;
const LEADER = [214, 39, 40], FOLLOWER = [31, 119, 180], FAILED = [140, 140, 140], OBSTACLE = [154, 154, 154];

// The pixel a world point goes to in a panel showing view box (x0, y0, x1, y1), computed
// here, apart from the page: the scale fits the box, the box's centre at the panel's.
function expectedPixel(box, w, h, x, y) {
  const s = Math.min(w / (box[2] - box[0]), h / (box[3] - box[1]));
  const cx = (box[0] + box[2]) / 2, cy = (box[1] + box[3]) / 2;
  return [w / 2 + (x - cx) * s, h / 2 - (y - cy) * s];
}
// Robots the page says it drew vs trajectory.csv at `step`: the largest miss, px.
function largestMiss(drawn, rows, box, w, h) {
  let worst = 0;
  for (const d of drawn) {
    const r = rows.find(q => q.robot === d.name);
    const [X, Y] = expectedPixel(box, w, h, +r.x, +r.y);
    worst = Math.max(worst, Math.hypot(d.px - X, d.py - Y));
  }
  return worst;
}

try {
  // ---- the paper's world: loading, positions, controls --------------------------------------
  const paperHtml = runAndView('paper.yaml', 'paper');
  const traj = csv(path.join(work, 'paper', 'trajectory.csv'));
  const { page, url, requests, errors } = await open(paperHtml);
  check('loads from file:// with no console error', errors.length === 0, errors.join('; '));
  check('no request leaves the file', requests.every(u => u === url), requests.filter(u => u !== url).join(', '));

  const box = [10, 5, 75, 40];
  await page.evaluate(b => window.formationView.setView(...b), box);
  const panel = await page.evaluate(() => window.formationView.panel(0));
  for (const t of [0, 40, 95]) {
    await page.evaluate(t => window.formationView.seek(t), t);
    const drawn = await page.evaluate(() => window.formationView.robots(0));
    const ft = await page.evaluate(() => window.formationView.frameTime(0));
    const step = Math.round(ft / 0.01);
    const rows = traj.filter(r => +r.step === step);
    const miss = largestMiss(drawn, rows, box, panel.width, panel.height);
    check('t = ' + t + ' s: every robot drawn where trajectory.csv has it, within 1 px (page state)', rows.length === 4 && miss <= 1,
      'largest miss ' + miss.toFixed(3) + ' px over ' + rows.length + ' rows');
    // The same positions in the browser's own picture.
    const shot = decodePng(await page.screenshot({ clip: { x: panel.left, y: panel.top, width: panel.width, height: panel.height } }));
    let bad = [];
    for (const r of rows) {
      const [X, Y] = expectedPixel(box, panel.width, panel.height, +r.x, +r.y);
      const want = r.robot === 'leader' ? LEADER : FOLLOWER, got = shot.at(X, Y);
      if (!colourNear(got, want)) bad.push(r.robot + ' at ' + X.toFixed(1) + ',' + Y.toFixed(1) + ' is ' + got);
    }
    check('t = ' + t + ' s: the screenshot has each robot\'s colour at its trajectory.csv pixel', bad.length === 0, bad.join('; '));
    if (t === 40) {
      // Negative control: the positions of 5 s later miss by far more than a pixel.
      const later = traj.filter(r => +r.step === step + 500);
      const m = largestMiss(drawn, later, box, panel.width, panel.height);
      check('negative control: positions 5 s off miss by more than 1 px', m > 1, 'largest miss ' + m.toFixed(3));
      let shotBad = 0;
      for (const r of later) { const [X, Y] = expectedPixel(box, panel.width, panel.height, +r.x, +r.y); if (!colourNear(shot.at(X, Y), r.robot === 'leader' ? LEADER : FOLLOWER)) shotBad++; }
      check('negative control: the screenshot lacks robots at positions 5 s off', shotBad > 0, shotBad + ' of 4 missing');
    }
  }

  // Play advances time; the slider and a click on a chart seek.
  await page.evaluate(() => window.formationView.seek(0));
  await page.evaluate(() => window.formationView.play());
  await page.waitForTimeout(600);
  const playedTo = await page.evaluate(() => { const t = window.formationView.time(); window.formationView.pause(); return t; });
  check('play advances time (0.6 s at 1x)', playedTo > 0.2 && playedTo < 3, 't = ' + playedTo);
  const end = await page.evaluate(() => window.formationView.end);
  const sliderBox = await (await page.$('#slider')).boundingBox();
  await page.mouse.click(sliderBox.x + sliderBox.width / 2, sliderBox.y + sliderBox.height / 2);
  const atHalf = await page.evaluate(() => window.formationView.time());
  check('a click at the slider\'s middle seeks to the middle', Math.abs(atHalf - end / 2) < end * 0.03, 't = ' + atHalf + ' of ' + end);
  const chart = await page.evaluate(() => window.formationView.chart('robot_robot'));
  const cx = chart.left + chart.box.x0 + (60 / chart.x1) * (chart.box.x1 - chart.box.x0);
  await page.mouse.click(cx, chart.top + (chart.box.y0 + chart.box.y1) / 2);
  const atChart = await page.evaluate(() => window.formationView.time());
  check('a click on a chart at t = 60 s seeks there', Math.abs(atChart - 60) < 0.5, 't = ' + atChart);

  // Zoom with the wheel keeps the point under the cursor.
  const mx = panel.left + 300, my = panel.top + 200;
  const before = await page.evaluate(() => window.formationView.toWorld(300, 200));
  const scale0 = (await page.evaluate(() => window.formationView.view())).scale;
  await page.mouse.move(mx, my);
  await page.mouse.wheel(0, -240);
  await page.waitForTimeout(100);
  const after = await page.evaluate(() => window.formationView.toWorld(300, 200));
  const scale1 = (await page.evaluate(() => window.formationView.view())).scale;
  check('the wheel zooms in', scale1 > scale0 * 1.2, scale0 + ' -> ' + scale1);
  check('zooming keeps the point under the cursor', Math.hypot(after[0] - before[0], after[1] - before[1]) < 1e-6 * Math.max(1, Math.abs(before[0])),
    before + ' -> ' + after);

  // Keyboard: space, arrows, +/-.
  await page.evaluate(b => { window.formationView.setView(...b); window.formationView.seek(40); }, box);
  await page.mouse.move(5, 5);
  await page.keyboard.press('Space');
  const playing = await page.evaluate(() => window.formationView.playing());
  await page.keyboard.press('Space');
  const stopped = !(await page.evaluate(() => window.formationView.playing()));
  check('space plays and pauses', playing && stopped);
  await page.evaluate(() => window.formationView.seek(40));
  await page.keyboard.press('ArrowRight');
  const stepped = await page.evaluate(() => window.formationView.time());
  check('the right arrow steps one recorded state', Math.abs(stepped - 40.1) < 1e-6, 't = ' + stepped);
  await page.keyboard.press('ArrowUp');
  check('the up arrow doubles the speed', (await page.evaluate(() => window.formationView.speed())) === 2);
  const s0 = (await page.evaluate(() => window.formationView.view())).scale;
  await page.keyboard.press('+');
  const s1 = (await page.evaluate(() => window.formationView.view())).scale;
  check('+ zooms in', Math.abs(s1 / s0 - 1.25) < 1e-9, s0 + ' -> ' + s1);

  // A zoom shows the trails drawn before it, moved and scaled, at once, and draws them
  // afresh once the view rests. A point of the leader's path at t = 20 s lies on a trail
  // pixel in both frames; the control, a point 3 m beside the path, does not.
  await page.evaluate(b => { window.formationView.setView(...b); window.formationView.seek(40); }, box);
  const lead20 = traj.find(r => +r.step === 2000 && r.robot === 'leader');
  const trailAt = await page.evaluate(lead => {
    const v = window.formationView, c = document.querySelector('.panel canvas'), g = c.getContext('2d');
    const dpr = c.width / v.view().width;
    // The leader's trail is red.
    const red = (x, y) => { const [X, Y] = v.toPixel(x, y); const d = g.getImageData(Math.round(X * dpr), Math.round(Y * dpr), 1, 1).data; return d[0] - d[2] > 25; };
    const layers0 = v.stats().trail_layers;
    v.zoom(1.25);
    const moved = { on: red(lead[0], lead[1]), off: red(lead[0], lead[1] + 3), layers: v.stats().trail_layers - layers0 };
    return new Promise(done => setTimeout(() => {
      v.redraw();
      done({ moved, rested: { on: red(lead[0], lead[1]), off: red(lead[0], lead[1] + 3), layers: v.stats().trail_layers - layers0 } });
    }, 400));
  }, [+lead20.x, +lead20.y]);
  check('a zoom moves the trails already drawn instead of drawing them again', trailAt.moved.layers === 0 && trailAt.moved.on && !trailAt.moved.off,
    JSON.stringify(trailAt.moved));
  check('once the view rests the trails are drawn afresh', trailAt.rested.layers >= 1 && trailAt.rested.on && !trailAt.rested.off,
    JSON.stringify(trailAt.rested));

  // Hover shows the right robot's numbers; a click follows it.
  await page.evaluate(b => { window.formationView.setView(...b); window.formationView.seek(40); }, box);
  const drawn40 = await page.evaluate(() => window.formationView.robots(0));
  const target = drawn40.find(d => d.name === 'follower2');
  await page.mouse.move(panel.left + target.px, panel.top + target.py);
  await page.waitForTimeout(50);
  const tipText = await page.$eval('#tip', e => (e.style.display === 'block' ? e.textContent : ''));
  const row = traj.find(r => +r.step === 4000 && r.robot === 'follower2');
  const num = async k => +(await page.$eval('#tip [data-k="' + k + '"]', e => e.textContent));
  const okNumbers = Math.abs((await num('x')) - +row.x) < 1e-3 && Math.abs((await num('y')) - +row.y) < 1e-3 &&
    Math.abs((await num('vx')) - +row.vx) < 1e-3 && Math.abs((await num('ux')) - +row.ux) < 1e-3;
  check('hovering follower2 shows its name, position, velocity and command', tipText.startsWith('follower2') && okNumbers, tipText);
  await page.mouse.click(panel.left + target.px, panel.top + target.py);
  check('a click on a robot follows it', (await page.evaluate(() => window.formationView.following())) === 'follower2');
  await page.keyboard.press('f');

  // Layer toggles hide their layer: a trail point and an obstacle's centre in the picture.
  await page.evaluate(b => { window.formationView.setView(...b); window.formationView.seek(95); }, box);
  await page.mouse.move(5, 5);
  const t20 = traj.find(r => +r.step === 2000 && r.robot === 'leader');
  const [TX, TY] = expectedPixel(box, panel.width, panel.height, +t20.x, +t20.y);
  const [OX, OY] = expectedPixel(box, panel.width, panel.height, 56, 23);  // the rock
  const grab = async () => decodePng(await page.screenshot({ clip: { x: panel.left, y: panel.top, width: panel.width, height: panel.height } }));
  let shot = await grab();
  const trailOn = shot.at(TX, TY), rockOn = shot.at(OX, OY);
  await page.evaluate(() => { window.formationView.setLayer('trails', false); window.formationView.setLayer('obstacles', false); });
  shot = await grab();
  const trailOff = shot.at(TX, TY), rockOff = shot.at(OX, OY);
  const white = c => c[0] > 225 && c[1] > 225 && c[2] > 225;
  check('the trails layer draws the leader\'s path, and its toggle hides it', !white(trailOn) && white(trailOff), trailOn + ' -> ' + trailOff);
  check('the obstacles layer draws the rock, and its toggle hides it', colourNear(rockOn, OBSTACLE) && !colourNear(rockOff, OBSTACLE), rockOn + ' -> ' + rockOff);
  await page.evaluate(() => { window.formationView.setLayer('trails', true); window.formationView.setLayer('obstacles', true); });
  await page.close();

  // ---- faults and a moving obstacle, at the right times --------------------------------------
  {
    const { page } = await open(runAndView('faults/leader_fails_next_in_order.yaml', 'fault'));
    await page.evaluate(() => window.formationView.seek(20));
    const before = await page.evaluate(() => window.formationView.robots(0));
    await page.evaluate(() => window.formationView.seek(30));
    const after = await page.evaluate(() => window.formationView.robots(0));
    const role = (list, name) => list.find(d => d.name === name).role;
    check('before the fault (t = 20 s) the leader leads', role(before, 'leader') === 'leader' && role(before, 'follower3') === 'follower');
    check('after it (t = 30 s) the leader is failed and follower3 leads', role(after, 'leader') === 'failed' && role(after, 'follower3') === 'leader',
      role(after, 'leader') + ', ' + role(after, 'follower3'));
    const p = await page.evaluate(() => window.formationView.panel(0));
    const shot = decodePng(await page.screenshot({ clip: { x: p.left, y: p.top, width: p.width, height: p.height } }));
    const l = after.find(d => d.name === 'leader'), f3 = after.find(d => d.name === 'follower3');
    check('the screenshot draws the failed robot grey and the new leader red',
      colourNear(shot.at(l.px + l.r * 0.6, l.py), FAILED) && colourNear(shot.at(f3.px, f3.py), LEADER),
      shot.at(l.px + l.r * 0.6, l.py) + ' and ' + shot.at(f3.px, f3.py));
    await page.close();
  }
  {
    const { page } = await open(runAndView('faults/moving_obstacle.yaml', 'moving'));
    const rows = csv(path.join(work, 'moving', 'obstacles.csv'));
    // A view that holds the obstacle's whole path.
    const xs = rows.map(r => +r.x), ys = rows.map(r => +r.y);
    await page.evaluate(b => window.formationView.setView(...b),
      [Math.min(...xs) - 5, Math.min(...ys) - 5, Math.max(...xs) + 5, Math.max(...ys) + 5]);
    let worst = 0, shotBad = [];
    for (const t of [5, 20, 40]) {
      await page.evaluate(t => window.formationView.seek(t), t);
      const ft = await page.evaluate(() => window.formationView.frameTime(0));
      const obs = await page.evaluate(() => window.formationView.obstacles(0));
      const p = await page.evaluate(() => window.formationView.panel(0));
      const shot = decodePng(await page.screenshot({ clip: { x: p.left, y: p.top, width: p.width, height: p.height } }));
      for (const o of obs) {
        const r = rows.find(q => q.obstacle === o.name && Math.abs(+q.t - ft) < 1e-6);
        worst = Math.max(worst, Math.hypot(o.x - +r.x, o.y - +r.y));
        if (o.present && !colourNear(shot.at(o.px, o.py), OBSTACLE)) shotBad.push(o.name + ' at t = ' + t + ': ' + shot.at(o.px, o.py));
      }
    }
    check('the moving obstacle is drawn where obstacles.csv has it at t = 5, 20, 40 s', worst < 1e-3, 'largest miss ' + worst + ' m');
    check('the screenshot has the moving obstacle at those places', shotBad.length === 0, shotBad.join('; '));
    await page.close();
  }

  // ---- two runs side by side, in step; and decimation -----------------------------------------
  {
    runAndView('compare/apf.yaml', 'apf');
    runAndView('compare/consensus.yaml', 'consensus');
    const both = path.join(work, 'both.html');
    sh('view', path.join(work, 'apf'), path.join(work, 'consensus'), '-o', both, '--force', '--quiet');
    const { page, errors } = await open(both);
    await page.evaluate(() => window.formationView.seek(33.333));
    const f = await page.evaluate(() => [window.formationView.frameTime(0), window.formationView.frameTime(1)]);
    // Both show the last recorded state at or before the time (they record every 0.1 s).
    check('two runs play side by side, in step', errors.length === 0 && f[0] === f[1] && f[0] <= 33.333 && 33.333 - f[0] < 0.1 + 1e-9,
      JSON.stringify(f));
    await page.close();

    const small = path.join(work, 'small.html');
    sh('view', path.join(work, 'paper'), '-o', small, '--force', '--quiet', '--max-size', '0.2');
    const size = fs.statSync(small).size;
    const { page: p2 } = await open(small);
    const noteText = await p2.$eval('#note', e => e.textContent);
    const stride = await p2.evaluate(() => window.formationView.stride);
    check('a page over --max-size is decimated to fit, and says so', size <= 0.2e6 && stride > 1 && noteText.startsWith('Decimated: 1 in ' + stride),
      size + ' bytes, stride ' + stride + ', note "' + noteText + '"');
    await p2.close();
  }

  // ---- hostile strings from a run folder stay text ----------------------------------------------
  // Names and an event's detail that would run script if the page took them as HTML; every
  // robot hovered and clicked, the page played to its end: no handler and no script ran, no
  // dialog opened, and the tip shows the strings as text. The control: the same page with
  // its data's escapes undone (one unescaped field) runs the planted script.
  {
    const dir = path.join(work, 'hostile');
    const yaml = [
      'name: "</script><script>window.__pwned = (window.__pwned || 0) + 1</script>"',
      'time: {dt: 0.05, duration: 4}', 'goal: {position: [6, 0]}', 'formation: {shape: wedge, spacing: 1.5}',
      'controller: {type: leader_follower}',
      'robots:',
      '  - {name: "<img src=x onerror=\\"window.__pwned = 1\\">", position: [0, 0], leader: true}',
      '  - {name: "<!--<script>", position: [-1.2, 1]}',
      '  - {name: "a&amp;<b onmouseover=window.__pwned=1>b</b>", position: [-1.2, -1]}',
      'obstacles:', '  - {name: "<svg onload=window.__pwned=1>", position: [3, 3], radius: 0.4}',
      'events:', '  - {at: 1, fail: "<!--<script>", mode: stop}',
      ''].join('\n');
    fs.writeFileSync(path.join(work, 'hostile.yaml'), yaml);
    sh('run', path.join(work, 'hostile.yaml'), '--out', dir, '--quiet', '--force');
    // The event's detail as the audit planted it.
    const ev = path.join(dir, 'events.csv');
    fs.writeFileSync(ev, fs.readFileSync(ev, 'utf8').replace(/mode=stop/, '"mode=<img src=x onerror=window.__pwned=1>"'));
    const file = path.join(work, 'hostile.html');
    sh('view', dir, '-o', file, '--force', '--quiet', '--title', '<!--<script>alert(1)</script>');
    const { page, errors } = await open(file);
    let dialogs = 0;
    page.on('dialog', d => { dialogs++; d.dismiss(); });
    const panel = await page.evaluate(() => window.formationView.panel(0));
    const tips = [];
    for (const t of [0.5, 3.5]) {
      await page.evaluate(t => window.formationView.seek(t), t);
      const drawn = await page.evaluate(() => window.formationView.robots(0));
      for (const d of drawn) {
        await page.mouse.move(panel.left + d.px, panel.top + d.py);
        tips.push(await page.$eval('#tip', e => e.textContent));
      }
      // A click follows a robot and moves the view: each robot where it is drawn then.
      for (let k = 0; k < drawn.length; k++) {
        const d = (await page.evaluate(() => window.formationView.robots(0)))[k];
        await page.mouse.click(panel.left + d.px, panel.top + d.py);
      }
    }
    await page.mouse.move(5, 5);
    await page.evaluate(() => { window.formationView.seek(0); window.formationView.play(); });
    await page.waitForTimeout(600);
    const ran = await page.evaluate(() => window.__pwned);
    const caption = await page.$eval('.caption', e => e.textContent);
    check('hostile names and event details stay text: no script ran', ran === undefined && dialogs === 0 && errors.length === 0,
      'pwned ' + ran + ', dialogs ' + dialogs + ', ' + errors.join('; '));
    check('the tip shows a hostile name and fail mode as text',
      tips.some(t => t.startsWith('<!--<script>') && t.includes('<img src=x onerror=window.__pwned=1>')), JSON.stringify(tips));
    check('the caption shows the world\'s hostile name as text', caption.includes('</script><script>'), caption);
    await page.close();
    // The control: the page with one field, the world's name (the first in its data),
    // unescaped.
    const raw = path.join(work, 'hostile_raw.html');
    const escaped = '\\u003c/script\\u003e\\u003cscript\\u003ewindow.__pwned = (window.__pwned || 0) + 1\\u003c/script\\u003e';
    const html = fs.readFileSync(file, 'utf8');
    check('the world\'s name stands escaped in the data', html.includes(escaped));
    fs.writeFileSync(raw, html.replace(escaped, '</script><script>window.__pwned = (window.__pwned || 0) + 1</script>'));
    const p3 = await browser.newPage();
    p3.on('dialog', d => d.dismiss());
    await p3.goto('file://' + path.resolve(raw));
    await p3.waitForTimeout(300);
    check('negative control: one unescaped field runs the planted script', (await p3.evaluate(() => window.__pwned)) !== undefined);
    await p3.close();
  }

  // ---- a path: the dashed path and the carrot where carrot.csv has them ------------------------
  {
    const file = runAndView('paths/door.yaml', 'door');
    const pathRows = csv(path.join(work, 'door', 'path.csv'));
    const carrots = csv(path.join(work, 'door', 'carrot.csv'));
    const { page, errors } = await open(file);
    const box = [-15, -6, 15, 14];
    await page.evaluate(b => { window.formationView.setView(...b); window.formationView.seek(20); }, box);
    const drawn = await page.evaluate(() => window.formationView.path(0));
    const panel = await page.evaluate(() => window.formationView.panel(0));
    const ft = await page.evaluate(() => window.formationView.frameTime(0));
    const row = carrots.find(r => Math.abs(+r.t - ft) < 1e-9);
    check('the path is drawn with every vertex of path.csv', drawn && drawn.points === pathRows.length, JSON.stringify(drawn));
    check('carrot.csv has the frame\'s carrot', row !== undefined, 'no row at t=' + ft);
    if (drawn && drawn.carrot && row) {
      const [X, Y] = expectedPixel(box, panel.width, panel.height, +row.x, +row.y);
      check('the carrot is drawn where carrot.csv puts it', Math.hypot(drawn.carrot.px - X, drawn.carrot.py - Y) < 1,
        drawn.carrot.px + ',' + drawn.carrot.py + ' vs ' + X + ',' + Y);
    } else {
      check('the carrot is drawn', false, JSON.stringify(drawn));
    }
    await page.evaluate(() => window.formationView.setLayer('path', false));
    check('the path layer can be turned off', (await page.evaluate(() => window.formationView.path(0))) === null);
    check('the path page logs no error', errors.length === 0, errors.join('; '));
    await page.close();
  }

  // ---- the request check can fail: a page that asks the network is caught --------------------
  {
    const leaky = path.join(work, 'leaky.html');
    fs.writeFileSync(leaky, '<!doctype html><html><body><img src="http://192.0.2.1/x.png"><script>window.formationView={ready:true}</script></body></html>');
    const { url, requests } = await open(leaky);
    check('negative control: a page that asks the network is caught', requests.some(u => u !== url), requests.join(', '));
  }
} finally {
  await browser.close();
}
console.log(failures ? failures + ' check(s) failed' : 'every check passed');
process.exit(failures ? 1 : 0);
