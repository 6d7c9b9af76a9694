// soave's report page: builds the layout, decodes the embedded data, and keeps the 3D view,
// the timeline, the plots, the moves table and the source in step with one clock.
import { loadData, indexAt } from './data.js';
import { ArmView } from './scene.js';
import { JointPlots, NEAR, color } from './plots.js';

const SPEEDS = [0.1, 0.25, 0.5, 1, 1.5, 2, 3, 4];
const $ = (tag, cls, parent, text) => {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text != null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
};
const pct = (u) => (u == null ? '' : `${(u * 100).toFixed(1)} %`);
const fmt = (t) => t.toFixed(3);

function layout(meta) {
  const app = document.getElementById('soave-app');
  const head = $('header', 'top', app);
  $('h1', null, head, meta.title);
  const chips = $('div', 'chips', head);
  const s = meta.summary || {};
  const chip = (k, v, cls) => { const c = $('span', 'chip ' + (cls || ''), chips); c.textContent = `${k}: ${v}`; };
  chip('robot', meta.robot.name);
  if (typeof s.cycle_time === 'number') chip('cycle', `${fmt(s.cycle_time)} s`);
  chip('moves', meta.moves.length);
  for (const key of ['limits_held', 'holds', 'within_limits', 'all_limits_held']) {
    if (typeof s[key] === 'boolean') chip('limits held', s[key] ? 'yes' : 'NO', s[key] ? 'ok' : 'bad');
  }
  if (s.incomplete || s.complete === false) chip('run', s.error && s.error.text ? `stopped: ${s.error.text}` : 'incomplete', 'bad');
  chip('samples', meta.samples.count.toLocaleString('en'));
  for (const w of meta.warnings || []) $('div', 'warning', head, w);

  const main = $('main', 'grid', app);
  const viewCol = $('section', 'view-col', main);
  const view = $('div', 'view', viewCol);
  const controls = $('div', 'controls', viewCol);
  const plotsCol = $('section', 'plots', main);
  const timeline = $('section', 'timeline', app);
  const bottom = $('section', 'bottom', app);
  const tableBox = $('div', 'moves', bottom);
  const sourceBox = $('div', 'source', bottom);
  return { view, controls, plotsCol, timeline, tableBox, sourceBox };
}

class Report {
  constructor(data, ui, arm, plots) {
    Object.assign(this, { data, ui, arm, plots });
    this.t0 = data.time[0];
    this.t1 = data.time[data.n - 1];
    this.t = this.t0;
    this.playing = false;
    this.speed = 1;
    this.q = new Float64Array(data.dof);
    this.lastFrame = null;
    this.currentMove = -1;
    this.currentLine = null;
  }

  // Joint vector at t: linear between the two samples around it.
  jointsAt(t) {
    const { time, q, dof, n } = this.data;
    const i = indexAt(time, t);
    const k = Math.min(i + 1, n - 1);
    const span = time[k] - time[i];
    const f = span > 0 ? Math.min(1, Math.max(0, (t - time[i]) / span)) : 0;
    for (let j = 0; j < dof; j++) this.q[j] = q[j][i] + f * (q[j][k] - q[j][i]);
    return i;
  }

  seek(t) {
    this.t = Math.min(this.t1, Math.max(this.t0, Number(t)));
    this.update();
  }

  play() {
    if (this.t >= this.t1) this.t = this.t0;
    this.playing = true;
    this.lastFrame = null;
    this.ui.playBtn.textContent = '❚❚ pause';
  }

  pause() {
    this.playing = false;
    this.ui.playBtn.textContent = '▶ play';
  }

  setSpeed(s) {
    const v = Number(s);
    if (!(v >= 0.1 && v <= 4)) throw new Error(`speed ${s}: allowed 0.1 to 4`);
    this.speed = v;
    this.ui.speedSel.value = String(v);
  }

  update() {
    this.index = this.jointsAt(this.t);
    this.arm.setJoints(this.q);
    const frac = this.t1 > this.t0 ? (this.t - this.t0) / (this.t1 - this.t0) : 0;
    this.ui.slider.value = String(Math.round(frac * 100000));
    this.ui.clock.textContent = `${fmt(this.t)} / ${fmt(this.t1)} s`;
    this.plots.setTime(this.t);
    this.ui.playhead.style.left = `${frac * 100}%`;
    this.updateProgram();
  }

  updateProgram() {
    const m = this.data.meta;
    let mv = -1;
    for (const row of m.moves) if (row.start <= this.t + 1e-12 && this.t <= row.end + 1e-12) { mv = row.index; if (this.t < row.end) break; }
    if (mv !== this.currentMove) {
      if (this.currentMove >= 0) this.ui.rows[this.currentMove]?.classList.remove('current');
      if (mv >= 0) this.ui.rows[mv]?.classList.add('current');
      this.ui.blocks.forEach((b, k) => b.classList.toggle('current', k === mv));
      this.currentMove = mv;
    }
    // the running line: the move running now, else the last event before now
    let ev = null;
    for (const e of m.events) {
      if (e.time > this.t + 1e-12) break;
      if (e.kind === 'move' && e.end != null && e.end < this.t && ev && ev.kind === 'move') { ev = e; continue; }
      ev = e;
    }
    const running = mv >= 0 ? m.events.find((e) => e.move === mv) || ev : ev;
    const line = running ? running.line : null;
    this.ui.now.textContent = running ? `${line != null ? `line ${line}: ` : ''}${running.label}` : '—';
    if (line !== this.currentLine) {
      this.currentLine = line;
      const src = this.ui.srcLines;
      if (src) {
        src.forEach((el) => el.classList.remove('current'));
        const el = line != null ? src[line - 1] : null;
        if (el) {
          el.classList.add('current');
          const box = this.ui.srcPre;
          box.scrollTop = el.offsetTop - box.clientHeight / 2;
        }
      }
    }
  }

  frame(now) {
    this.frames = (this.frames || 0) + 1;
    if (this.playing) {
      if (this.lastFrame != null) {
        this.t += ((now - this.lastFrame) / 1000) * this.speed;
        if (this.t >= this.t1) { this.t = this.t1; this.pause(); }
        this.update();
      }
      this.lastFrame = now;
    }
    this.arm.render();
  }

  state() {
    return {
      time: this.t,
      start: this.t0,
      end: this.t1,
      index: this.index,
      q: Array.from(this.q),
      tcp: this.arm.tcp(),
      playing: this.playing,
      speed: this.speed,
      moves: this.data.meta.moves.length,
      tableRows: this.ui.rows.length,
      currentMove: this.currentMove,
      currentLine: this.currentLine,
      samples: this.data.n,
      frames: this.frames || 0,
    };
  }
}

function buildControls(box, r) {
  const ui = r.ui;
  ui.playBtn = $('button', 'play', box, '▶ play');
  ui.playBtn.onclick = () => (r.playing ? r.pause() : r.play());
  ui.slider = $('input', 'scrub', box);
  Object.assign(ui.slider, { type: 'range', min: '0', max: '100000', step: '1', value: '0' });
  ui.slider.setAttribute('aria-label', 'time');
  ui.slider.oninput = () => r.seek(r.t0 + (Number(ui.slider.value) / 100000) * (r.t1 - r.t0));
  ui.clock = $('span', 'clock', box);
  const lab = $('label', 'speed', box, 'speed ');
  ui.speedSel = $('select', null, lab);
  for (const s of SPEEDS) {
    const o = $('option', null, ui.speedSel, `${s}x`);
    o.value = String(s);
  }
  ui.speedSel.value = '1';
  ui.speedSel.onchange = () => r.setSpeed(ui.speedSel.value);
  ui.now = $('div', 'now', box, '—');
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); r.playing ? r.pause() : r.play(); }
  });
}

function buildTimeline(box, r) {
  const m = r.data.meta;
  const span = r.t1 - r.t0 || 1;
  const x = (t) => `${((t - r.t0) / span) * 100}%`;
  const w = (a, b) => `${Math.max(0.15, ((b - a) / span) * 100)}%`;
  $('h2', null, box, 'Timeline');
  const lanes = $('div', 'lanes', box);
  const lane = (name) => { const l = $('div', 'lane', lanes); $('span', 'lane-name', l, name); return $('div', 'track', l); };
  const moves = lane('moves'), waits = lane('waits'), io = lane('I/O, hand, write');
  r.ui.blocks = [];
  for (const row of m.moves) {
    const b = $('div', `block kind-${row.kind}`, moves, row.target || '');
    b.style.left = x(row.start);
    b.style.width = w(row.start, row.end);
    b.title = `move ${row.index + 1} (${row.kind}) ${row.target ? 'to ' + row.target : ''}: ${fmt(row.start)}–${fmt(row.end)} s${row.line ? ', line ' + row.line : ''}`;
    b.onclick = () => r.seek(row.start);
    r.ui.blocks.push(b);
  }
  for (const bl of m.blends) {
    const b = $('div', 'blend', moves);
    b.style.left = x(bl.start);
    b.style.width = w(bl.start, bl.end);
    b.title = `blend of move ${bl.from + 1} into ${bl.from + 2}: ${fmt(bl.start)}–${fmt(bl.end)} s`;
  }
  for (const e of m.events) {
    if (e.kind === 'move') continue;
    if (e.end != null && e.end > e.time) {
      const b = $('div', `block kind-${e.kind}`, waits, e.label);
      b.style.left = x(e.time);
      b.style.width = w(e.time, e.end);
      b.title = `${e.label}: ${fmt(e.time)}–${fmt(e.end)} s${e.line ? ', line ' + e.line : ''}`;
      b.onclick = () => r.seek(e.time);
    } else {
      const tick = $('div', `tick kind-${e.kind}`, io);
      tick.style.left = x(e.time);
      tick.title = `${fmt(e.time)} s${e.line ? ', line ' + e.line : ''}: ${e.label}`;
      tick.onclick = () => r.seek(e.time);
    }
  }
  r.ui.playhead = $('div', 'playhead', $('div', 'overlay', lanes));
}

function buildTable(box, r) {
  const m = r.data.meta;
  $('h2', null, box, `Moves (${m.moves.length})`);
  const wrap = $('div', 'table-wrap', box);
  const t = $('table', 'moves-table', wrap);
  const head = $('tr', null, $('thead', null, t));
  for (const h of ['#', 'type', 'target', 'start [s]', 'duration [s]', 'blend [s]', 'binding joint', 'position', 'velocity', 'acceleration', 'torque', 'line']) $('th', null, head, h);
  const body = $('tbody', null, t);
  r.ui.rows = [];
  for (const row of m.moves) {
    const tr = $('tr', null, body);
    const j = row.binding;
    const cell = (v, cls) => { const td = $('td', cls, tr, v); return td; };
    cell(String(row.index + 1));
    cell(row.kind);
    cell(row.target ?? '—');
    cell(fmt(row.start), 'num');
    cell(fmt(row.end - row.start), 'num');
    cell(row.blend != null ? fmt(row.blend) : 'stop', 'num');
    const bj = cell(j != null ? `J${j + 1} (${row.binding_limit})` : '—');
    if (j != null) bj.style.color = color(j);
    for (const arr of [row.use_position, row.use_velocity, row.use_acceleration, row.use_torque]) {
      const u = j != null && arr.length ? arr[j] : null;
      const td = cell(pct(u), 'num' + (u != null && u >= NEAR ? ' near' : ''));
      if (arr.length) td.title = arr.map((v, k) => `J${k + 1} ${pct(v)}`).join('\n');
    }
    cell(row.line != null ? String(row.line) : '');
    tr.onclick = () => r.seek(row.start);
    r.ui.rows.push(tr);
  }
}

function buildSource(box, r) {
  const src = r.data.meta.source;
  r.ui.srcLines = null;
  if (!src) {
    box.style.display = 'none';
    return;
  }
  $('h2', null, box, `Program: ${src.name}`);
  const pre = $('pre', 'code', box);
  r.ui.srcPre = pre;
  r.ui.srcLines = src.text.split('\n').map((text, i) => {
    const line = $('div', 'src-line', pre);
    $('span', 'ln', line, String(i + 1));
    $('span', 'tx', line, text);
    line.onclick = () => {
      const e = r.data.meta.events.find((ev) => ev.line === i + 1);
      if (e) r.seek(e.time);
    };
    return line;
  });
}

async function main() {
  const started = performance.now();
  const data = await loadData();
  const ui = layout(data.meta);
  const arm = new ArmView(ui.view, data.meta);
  arm.setupCamera();
  arm.addPath(data);
  const visuals = arm.loadVisuals();
  let r = null;
  const plots = new JointPlots(ui.plotsCol, data, (t) => r && r.seek(t));
  r = new Report(data, { ...ui }, arm, plots);
  buildControls(ui.controls, r);
  buildTimeline(ui.timeline, r);
  buildTable(ui.tableBox, r);
  buildSource(ui.sourceBox, r);
  await visuals;
  r.update();
  arm.render();
  const loop = (now) => { r.frame(now); requestAnimationFrame(loop); };
  requestAnimationFrame(loop);
  const api = {
    state: () => r.state(),
    seek: (t) => { r.seek(t); arm.render(); return r.state(); },
    play: () => r.play(),
    pause: () => r.pause(),
    setSpeed: (s) => r.setSpeed(s),
    nearLimits: () => plots.near.map((v) => ({ ...v })),
    screen: (p) => arm.screen(p),
    scene: () => arm.info(),
    // time from the start of navigation to the first drawn frame [ms], and of the set-up alone
    readyAt: performance.now(),
    setupMs: performance.now() - started,
  };
  window.soaveReport = api;
  document.body.dataset.ready = 'true';
}

main().catch((e) => {
  console.error('soave report:', e);
  const box = document.getElementById('soave-app') || document.body;
  const p = document.createElement('pre');
  p.className = 'fatal';
  p.textContent = `The report could not be shown: ${e && e.stack ? e.stack : e}`;
  box.appendChild(p);
});
