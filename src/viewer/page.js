// rhino graphic simulator: draws a "rhino-trace 2" trace of the RHINO XR-2.
// Plain script, no dependencies; the trace is the JSON in <script id="trace">,
// the executed path between samples comes from rhinoExecuted (executed.js).
(function () {
  'use strict';

  var doc = document;
  function $(id) { return doc.getElementById(id); }
  function el(tag, cls, text) {
    var e = doc.createElement(tag);
    if (cls) e.className = cls;
    if (text != null) e.textContent = text;
    return e;
  }

  var D2R = Math.PI / 180;
  var FOV = 34 * D2R;
  var NEAR = 20;
  var PALETTE = ['#2b62d9', '#e07b1a', '#1f8a4c', '#8e44ad', '#0f8b8d', '#7f5539', '#b03a78', '#556270'];
  var COL = {
    link: '#f0a53c', linkHi: '#ffd28a', linkLo: '#c77d17',
    joint: '#3b4553', jointHi: '#6d7886',
    column: '#59636f', columnHi: '#8a94a0',
    finger: '#48515d', fingerHi: '#7a848f',
    near: '#d23a2e', nearHi: '#f39186',
    err: '#d23a2e', accent: '#2b62d9'
  };

  // ---------------------------------------------------------------- trace
  var stateEl = $('state');
  var T;
  try {
    var traceEl = $('trace');
    T = JSON.parse(traceEl.textContent);
    // the text is no longer needed: free it (it can be tens of megabytes)
    traceEl.textContent = '';
    if (!T || typeof T !== 'object') throw new Error('the trace is not a JSON object');
    if (!Array.isArray(T.samples) || T.samples.length === 0) throw new Error('the trace has no samples');
    if (!T.robot || !Array.isArray(T.robot.joints) || T.robot.joints.length === 0) throw new Error('the trace has no robot joints');
  } catch (e) {
    fatal(e && e.message ? e.message : String(e));
    return;
  }

  function fatal(msg) {
    var f = $('fatal');
    f.textContent = '';
    f.appendChild(el('b', null, 'This simulation cannot be shown. '));
    f.appendChild(doc.createTextNode(msg));
    f.hidden = false;
    $('app').classList.add('dead');
    stateEl.textContent = JSON.stringify({ sample: null, line: null, links_deg: [], tip_mm: null, error: { code: 'TRACE', message: msg } });
    doc.body.setAttribute('data-ready', '1');
  }

  var robot = T.robot;
  var J = robot.joints;
  var NJ = J.length;
  var S = T.samples;
  var NS = S.length;
  var SEG = Array.isArray(T.segments) ? T.segments : [];
  var DIAG = Array.isArray(T.diagnostics) ? T.diagnostics : [];
  var FRAMES = Array.isArray(T.frames) ? T.frames : [];
  var FAILED = T.failed_target && T.failed_target.pose ? T.failed_target : null;
  var SRC = T.source || {};
  var LINES = Array.isArray(SRC.lines) ? SRC.lines : [];
  var LIMITS = T.limits || {};
  var GRIP = robot.gripper || null;
  var OBJECTS = Array.isArray(T.objects) ? T.objects : [];

  function num(v, d) { return typeof v === 'number' && isFinite(v) ? v : d; }
  function tOf(i) { return num(S[i].t, i); }
  var T_END = tOf(NS - 1);
  // The executed path's model (null: the samples alone, joined by lines).
  var EX = null;
  try { EX = typeof rhinoExecuted === 'function' ? rhinoExecuted(T) : null; } catch (e) { EX = null; }
  if (format(T.format) < 1 || format(T.format) > 2) console.warn('rhino viewer: trace format', T.format, 'is not "rhino-trace 2"');
  function format(f) { var m = /^rhino-trace (\d+)/.exec(String(f || '')); return m ? +m[1] : 0; }

  // ---------------------------------------------------------------- math
  function ident() { return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]; }
  function mul(a, b) {
    var o = new Array(16);
    for (var i = 0; i < 4; i++) {
      var a0 = a[i * 4], a1 = a[i * 4 + 1], a2 = a[i * 4 + 2], a3 = a[i * 4 + 3];
      o[i * 4] = a0 * b[0] + a1 * b[4] + a2 * b[8] + a3 * b[12];
      o[i * 4 + 1] = a0 * b[1] + a1 * b[5] + a2 * b[9] + a3 * b[13];
      o[i * 4 + 2] = a0 * b[2] + a1 * b[6] + a2 * b[10] + a3 * b[14];
      o[i * 4 + 3] = a0 * b[3] + a1 * b[7] + a2 * b[11] + a3 * b[15];
    }
    return o;
  }
  // Rz(theta) . Tz(d) . Tx(a) . Rx(alpha)
  function dh(th, d, a, al) {
    var ct = Math.cos(th), st = Math.sin(th), ca = Math.cos(al), sa = Math.sin(al);
    return [ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1];
  }
  // translation(t) . Rz(yaw) . Ry(pitch) . Rx(roll), rpy = [roll, pitch, yaw] in degrees
  function rpyPose(rpy, t) {
    var r = num(rpy[0], 0) * D2R, p = num(rpy[1], 0) * D2R, y = num(rpy[2], 0) * D2R;
    var cr = Math.cos(r), sr = Math.sin(r), cp = Math.cos(p), sp = Math.sin(p), cy = Math.cos(y), sy = Math.sin(y);
    return [
      cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, num(t[0], 0),
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, num(t[1], 0),
      -sp, cp * sr, cp * cr, num(t[2], 0),
      0, 0, 0, 1];
  }
  function flat(rows) {
    if (!Array.isArray(rows) || rows.length < 3) return null;
    var m = ident();
    for (var i = 0; i < 4 && i < rows.length; i++) for (var j = 0; j < 4; j++) m[i * 4 + j] = num(rows[i][j], m[i * 4 + j]);
    return m;
  }
  function org(m) { return [m[3], m[7], m[11]]; }
  function axis(m, k) { return [m[k], m[4 + k], m[8 + k]]; }
  function add(a, b, s) { return [a[0] + b[0] * s, a[1] + b[1] * s, a[2] + b[2] * s]; }
  function dist3(a, b) { var x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2]; return Math.sqrt(x * x + y * y + z * z); }
  function clamp(v, lo, hi) { return v < lo ? lo : v > hi ? hi : v; }

  var tool = robot.tool || {};
  var TOOL = rpyPose(tool.rpy_deg || [0, 0, 0], tool.translate_mm || [0, 0, 0]);

  // Forward kinematics: the frames of every joint, the points of the links
  // (for each joint the point after its d and the one after its a), the tip.
  function fk(links) {
    var m = ident();
    var frames = [m];
    var pts = [[0, 0, 0]];
    for (var i = 0; i < NJ; i++) {
      var j = J[i];
      var th = (num(links[i], 0) + num(j.offset_deg, 0)) * D2R;
      var d = num(j.d_mm, 0);
      pts.push(add(org(m), axis(m, 2), d));
      m = mul(m, dh(th, d, num(j.a_mm, 0), num(j.alpha_deg, 0) * D2R));
      frames.push(m);
      pts.push(org(m));
    }
    return { frames: frames, pts: pts, tip: mul(m, TOOL) };
  }

  // ---------------------------------------------------------------- per-sample tables (one pass)
  var pathXYZ = new Float64Array(NS * 3);
  var errFlag = new Uint8Array(NS);
  var nearFlag = new Uint8Array(NS);
  var errRanges = [], nearRanges = [];
  (function () {
    var e0 = -1, n0 = -1;
    for (var i = 0; i < NS; i++) {
      var s = S[i];
      var tp = s.tip;
      var x, y, z;
      if (tp && tp.length >= 3 && tp[0] && tp[0].length >= 4) { x = tp[0][3]; y = tp[1][3]; z = tp[2][3]; }
      else if (s.tip_mm && s.tip_mm.length >= 3) { x = s.tip_mm[0]; y = s.tip_mm[1]; z = s.tip_mm[2]; }
      else { var m = fk(s.links_deg || []).tip; x = m[3]; y = m[7]; z = m[11]; }
      pathXYZ[i * 3] = x; pathXYZ[i * 3 + 1] = y; pathXYZ[i * 3 + 2] = z;
      var f = s.flags;
      var e = f && f.error ? 1 : 0;
      var n = f && f.near_limit && f.near_limit.length ? 1 : 0;
      errFlag[i] = e; nearFlag[i] = n;
      if (e && e0 < 0) e0 = i;
      if (!e && e0 >= 0) { errRanges.push([e0, i - 1]); e0 = -1; }
      if (n && n0 < 0) n0 = i;
      if (!n && n0 >= 0) { nearRanges.push([n0, i - 1]); n0 = -1; }
    }
    if (e0 >= 0) errRanges.push([e0, NS - 1]);
    if (n0 >= 0) nearRanges.push([n0, NS - 1]);
  })();

  // The executed path (executed.js): the tip at every corner of the
  // staircase in counts and at every sample, with its time, the sample
  // under way (whose flags it takes) and its link angles; without a model,
  // the samples.
  var PT, ptXYZ, ptT, ptS, ptL;
  (function () {
    var p = EX ? EX.path(function (L) { var m = fk(L).tip; return [m[3], m[7], m[11]]; }) : null;
    if (p) { PT = p.n; ptXYZ = p.xyz; ptT = p.t; ptS = p.sample; ptL = p.links; return; }
    PT = NS; ptXYZ = pathXYZ; ptT = new Float64Array(NS); ptS = new Uint32Array(NS); ptL = new Float64Array(NS * NJ);
    for (var i = 0; i < NS; i++) {
      ptT[i] = tOf(i); ptS[i] = i;
      for (var k = 0; k < NJ; k++) ptL[i * NJ + k] = num((S[i].links_deg || [])[k], 0);
    }
  })();

  // Source lines -> the segments that ran them.
  var lineSegs = {};
  for (var si = 0; si < SEG.length; si++) {
    var ln = SEG[si].line;
    if (ln == null) continue;
    (lineSegs[ln] || (lineSegs[ln] = [])).push(si);
  }
  function segFirst(k) { var g = SEG[k]; return clamp(num(g.first_sample, 0), 0, NS - 1); }
  function segLast(k) { var g = SEG[k]; return clamp(num(g.first_sample, 0) + Math.max(num(g.samples, 0), 1) - 1, 0, NS - 1); }

  // Ghosts: the arm at each MOVE's (and MOVES') end, one per distinct pose (FK done when first drawn).
  var ghosts = [];
  (function () {
    var seen = new Map();
    for (var k = 0; k < SEG.length; k++) {
      var g = SEG[k];
      if ((g.kind !== 'move' && g.kind !== 'moves') || !(g.samples > 0)) continue;
      var last = segLast(k);
      var L = S[last].links_deg || [];
      var key = Math.round(num(S[last].gripper, 0));
      for (var i = 0; i < L.length; i++) key = key * 7919 + Math.round(L[i] * 10);
      if (seen.has(key)) { if (g.error) ghosts[seen.get(key)].err = true; continue; }
      seen.set(key, ghosts.length);
      ghosts.push({ sample: last, seg: k, err: !!g.error, chain: null });
      if (ghosts.length >= 400) break;
    }
  })();

  // The scene's extent, for fitting the view.
  var bounds = (function () {
    var b = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
    function put(p) { for (var k = 0; k < 3; k++) { if (p[k] < b[k]) b[k] = p[k]; if (p[k] > b[k + 3]) b[k + 3] = p[k]; } }
    var step = Math.max(1, Math.floor(NS / 5000));
    for (var i = 0; i < NS; i += step) put([pathXYZ[i * 3], pathXYZ[i * 3 + 1], pathXYZ[i * 3 + 2]]);
    step = Math.max(1, Math.floor(PT / 5000));
    for (i = 0; i < PT; i += step) put([ptXYZ[i * 3], ptXYZ[i * 3 + 1], ptXYZ[i * 3 + 2]]);
    put([pathXYZ[NS * 3 - 3], pathXYZ[NS * 3 - 2], pathXYZ[NS * 3 - 1]]);
    var ch = fk(S[0].links_deg || []);
    ch.pts.forEach(put);
    put([-90, -90, 0]); put([90, 90, 0]);
    FRAMES.forEach(function (f) { var m = flat(f.pose); if (m) put(org(m)); });
    if (FAILED) { var m = flat(FAILED.pose); if (m) put(org(m)); }
    return b;
  })();
  var CENTER = [(bounds[0] + bounds[3]) / 2, (bounds[1] + bounds[4]) / 2, (bounds[2] + bounds[5]) / 2];
  var RADIUS = Math.max(200, 0.5 * Math.sqrt(Math.pow(bounds[3] - bounds[0], 2) + Math.pow(bounds[4] - bounds[1], 2) + Math.pow(bounds[5] - bounds[2], 2)));

  // The table's grid: the scene's footprint rounded out to 100 mm.
  var GRID = (function () {
    var m = 120;
    return {
      x0: Math.floor((Math.min(bounds[0], -200) - m) / 100) * 100,
      x1: Math.ceil((Math.max(bounds[3], 200) + m) / 100) * 100,
      y0: Math.floor((Math.min(bounds[1], -250) - m) / 100) * 100,
      y1: Math.ceil((Math.max(bounds[4], 250) + m) / 100) * 100
    };
  })();

  // ---------------------------------------------------------------- state
  var cur = 0;
  var playing = false;
  var playT = 0;
  // The time shown: a sample's own, or a time between two on the executed path.
  var nowT = 0;
  var lastNow = 0;
  var speed = 1;
  var show = { path: true, ghosts: true, frames: true };
  var cam = { mode: 'persp', az: -58 * D2R, el: 24 * D2R, dist: 1500, target: CENTER.slice(), scale: 1 };

  // ---------------------------------------------------------------- canvases
  var dpr = Math.max(1, Math.min(3, window.devicePixelRatio || 1));
  function sizeCanvas(c) {
    var r = c.getBoundingClientRect();
    var w = Math.max(1, Math.round(r.width)), h = Math.max(1, Math.round(r.height));
    if (c.width !== Math.round(w * dpr) || c.height !== Math.round(h * dpr)) {
      c.width = Math.round(w * dpr);
      c.height = Math.round(h * dpr);
    }
    c.cw = w; c.ch = h;
    return c;
  }
  var view = $('view'), vctx = view.getContext('2d');
  var plot = $('plot'), pctx = plot.getContext('2d');
  var track = $('track'), tctx = track.getContext('2d');
  var shadowCanvas = doc.createElement('canvas'), sctx = shadowCanvas.getContext('2d');
  var plotBase = doc.createElement('canvas');
  var plotBaseKey = '';

  // ---------------------------------------------------------------- projection
  var V = null;
  var BASES = {
    top: { f: [0, 0, -1], r: [1, 0, 0], u: [0, 1, 0], name: 'Top', axes: 'x \u2192  y \u2191' },
    front: { f: [-1, 0, 0], r: [0, 1, 0], u: [0, 0, 1], name: 'Front', axes: 'y \u2192  z \u2191' },
    side: { f: [0, 1, 0], r: [1, 0, 0], u: [0, 0, 1], name: 'Side', axes: 'x \u2192  z \u2191' }
  };
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function unit(a) { var l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; }
  function basisOf(mode) {
    if (mode !== 'persp') return BASES[mode];
    var ce = Math.cos(cam.el), se = Math.sin(cam.el);
    var dir = [ce * Math.cos(cam.az), ce * Math.sin(cam.az), se];
    var f = [-dir[0], -dir[1], -dir[2]];
    var r = unit(cross(f, [0, 0, 1]));
    return { f: f, r: r, u: cross(r, f), dir: dir };
  }
  function setupProjection(W, H) {
    var b = basisOf(cam.mode);
    var ortho = cam.mode !== 'persp';
    var eye = ortho ? add(cam.target, b.f, -20000) : add(cam.target, b.dir, cam.dist);
    V = {
      r: b.r, u: b.u, f: b.f, eye: eye, ortho: ortho, W: W, H: H, cx: W / 2, cy: H / 2,
      focal: (H / 2) / Math.tan(FOV / 2), s: cam.scale
    };
  }
  // Projects (x, y, z) into out[o..o+2] = screen x, y, depth; returns px per mm there, 0 if behind the eye.
  function proj(x, y, z, out, o) {
    var dx = x - V.eye[0], dy = y - V.eye[1], dz = z - V.eye[2];
    var r = V.r, u = V.u, f = V.f;
    var xc = dx * r[0] + dy * r[1] + dz * r[2];
    var yc = dx * u[0] + dy * u[1] + dz * u[2];
    var zc = dx * f[0] + dy * f[1] + dz * f[2];
    out[o + 2] = zc;
    if (V.ortho) { out[o] = V.cx + V.s * xc; out[o + 1] = V.cy - V.s * yc; return V.s; }
    if (zc < NEAR) { out[o] = 0; out[o + 1] = 0; return 0; }
    var k = V.focal / zc;
    out[o] = V.cx + k * xc; out[o + 1] = V.cy - k * yc;
    return k;
  }
  var P = new Float64Array(3), Q = new Float64Array(3);
  function P3(p) { return proj(p[0], p[1], p[2], P, 0); }
  // A 3D segment into the current path, clipped at the near plane.
  function seg3(ctx, a, b) {
    var ka = proj(a[0], a[1], a[2], P, 0), kb = proj(b[0], b[1], b[2], Q, 0);
    if (ka && kb) { ctx.moveTo(P[0], P[1]); ctx.lineTo(Q[0], Q[1]); return; }
    if (!ka && !kb) return;
    var za = P[2], zb = Q[2], t = (NEAR + 1 - za) / (zb - za);
    var c = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t];
    if (ka) { ctx.moveTo(P[0], P[1]); proj(c[0], c[1], c[2], Q, 0); ctx.lineTo(Q[0], Q[1]); }
    else { ctx.moveTo(Q[0], Q[1]); proj(c[0], c[1], c[2], P, 0); ctx.lineTo(P[0], P[1]); }
  }

  // The points the view is fitted to: the path, the frames, the arm at its
  // start and at every MOVE's end, the failed target, the base.
  var fitPts = null;
  function fitPoints() {
    if (fitPts) return fitPts;
    var out = [];
    var step = Math.max(1, Math.floor(NS / 2000));
    for (var i = 0; i < NS; i += step) out.push([pathXYZ[i * 3], pathXYZ[i * 3 + 1], pathXYZ[i * 3 + 2]]);
    step = Math.max(1, Math.floor(PT / 2000));
    for (i = 0; i < PT; i += step) out.push([ptXYZ[i * 3], ptXYZ[i * 3 + 1], ptXYZ[i * 3 + 2]]);
    out.push([pathXYZ[NS * 3 - 3], pathXYZ[NS * 3 - 2], pathXYZ[NS * 3 - 1]]);
    fk(S[0].links_deg || []).pts.forEach(function (p) { out.push(p); });
    ghosts.forEach(function (g) { if (!g.chain) g.chain = fk(S[g.sample].links_deg || []); g.chain.pts.forEach(function (p) { out.push(p); }); });
    FRAMES.forEach(function (f) { var m = flat(f.pose); if (m) out.push(org(m)); });
    if (FAILED) { var m = flat(FAILED.pose); if (m) { out.push(org(m)); out.push(add(org(m), axis(m, 2), -110)); } }
    for (var a = 0; a < 8; a++) out.push([90 * Math.cos(a * Math.PI / 4), 90 * Math.sin(a * Math.PI / 4), 0]);
    fitPts = out;
    return out;
  }
  var AZ0 = -58 * D2R, EL0 = 24 * D2R;
  function resetView() {
    cam.az = AZ0; cam.el = EL0;
    fitView();
    requestRender();
  }
  var FIT_MARGIN = { l: 40, r: 40, t: 72, b: 44 };
  function fitView() {
    var W = view.cw || 800, H = view.ch || 500;
    var pts = fitPoints();
    var aw = Math.max(100, W - FIT_MARGIN.l - FIT_MARGIN.r), ah = Math.max(100, H - FIT_MARGIN.t - FIT_MARGIN.b);
    // the centre of the free area, where the scene goes
    var ox = (FIT_MARGIN.l - FIT_MARGIN.r) / 2, oy = (FIT_MARGIN.t - FIT_MARGIN.b) / 2;
    cam.target = CENTER.slice();
    if (cam.mode === 'persp') {
      var half = Math.min(FOV / 2, Math.atan(Math.tan(FOV / 2) * W / H));
      cam.dist = RADIUS / Math.sin(half);
    } else cam.scale = 1;
    for (var it = 0; it < 6; it++) {
      setupProjection(W, H);
      var x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity, ok = true;
      for (var i = 0; i < pts.length; i++) {
        if (!proj(pts[i][0], pts[i][1], pts[i][2], P, 0)) { ok = false; break; }
        if (P[0] < x0) x0 = P[0]; if (P[0] > x1) x1 = P[0];
        if (P[1] < y0) y0 = P[1]; if (P[1] > y1) y1 = P[1];
      }
      if (!ok) { cam.dist *= 1.5; continue; }
      var b = basisOf(cam.mode);
      var k = cam.mode === 'persp' ? V.focal / cam.dist : cam.scale;
      var dx = (x0 + x1) / 2 - (W / 2 + ox), dy = (y0 + y1) / 2 - (H / 2 + oy);
      cam.target = add(add(cam.target, b.r, dx / k), b.u, -dy / k);
      var ratio = Math.max((x1 - x0) / aw, (y1 - y0) / ah, 1e-3);
      if (cam.mode === 'persp') cam.dist = clamp(cam.dist * (it < 5 ? Math.pow(ratio, 0.8) : 1), 150, 50000);
      else cam.scale = clamp(cam.scale / ratio, 0.02, 50);
    }
  }

  // ---------------------------------------------------------------- drawing the arm
  function gripperOpening(g) {
    // The profile's fingers (the cell check's), when the trace has them.
    var F = T.fingers;
    if (F && GRIP && typeof F.open_gap_mm === 'number' && typeof F.mm_per_count === 'number') {
      var shut = Math.abs(num(g, 0) - num(GRIP.open_counts, 0)) * F.mm_per_count;
      return Math.max(0, F.open_gap_mm - 2 * shut);
    }
    var openMM = GRIP && typeof GRIP.open_mm === 'number' ? GRIP.open_mm : 50;
    if (!GRIP) return openMM;
    var o = num(GRIP.open_counts, 0), c = num(GRIP.max_close_counts, 100);
    var frac = c === o ? 0 : clamp((num(g, o) - o) / (c - o), 0, 1);
    return openMM * (1 - 0.9 * frac);
  }
  function linkRadius(i) { return [30, 17, 14, 12, 11, 10, 10, 10][Math.min(i, 7)]; }

  // The arm's parts: capsules {a, b, r, c (colour), h (highlight)}.
  function armParts(ch, g, near) {
    var parts = [];
    var pts = ch.pts, fr = ch.frames;
    function cap(a, b, r, c, h, minLen) { if (dist3(a, b) > (minLen || 0.5)) parts.push({ a: a, b: b, r: r, c: c, h: h }); else if (!minLen) parts.push({ a: a, b: b, r: r, c: c, h: h }); }
    for (var i = 0; i < NJ; i++) {
      var last = i === NJ - 1;
      var r = linkRadius(i);
      var cN = near[i] ? COL.near : (i === 0 ? COL.column : COL.link);
      var hN = near[i] ? COL.nearHi : (i === 0 ? COL.columnHi : COL.linkHi);
      if (!last) {
        cap(pts[2 * i], pts[2 * i + 1], r, cN, hN, 0.5);
        cap(pts[2 * i + 1], pts[2 * i + 2], r, cN, hN, 0.5);
      }
      if (i > 0) {
        // the joint's axis: a short, fat collar along z of frame i
        var o = org(fr[i]), z = axis(fr[i], 2);
        var w = Math.max(6, linkRadius(i) * (i === NJ - 1 ? 0.6 : 1.25));
        var jr = linkRadius(i) * 1.3 + 3;
        parts.push({ a: add(o, z, -w), b: add(o, z, w), r: jr, c: near[i] ? COL.near : COL.joint, h: near[i] ? COL.nearHi : COL.jointHi, bias: -2 });
      }
    }
    // wrist and gripper: from the last joint's origin along the approach vector to the tip
    var tip = ch.tip;
    var p = org(tip), a = axis(tip, 2), ov = axis(tip, 1);
    var wristStart = org(fr[NJ - 1]);
    var fl = 42;
    var palm = add(p, a, -fl);
    var lastNear = near[NJ - 1];
    if (dist3(wristStart, palm) > 1) parts.push({ a: wristStart, b: add(palm, a, -6), r: 13, c: lastNear ? COL.near : COL.link, h: lastNear ? COL.nearHi : COL.linkHi });
    var half = gripperOpening(g) / 2;
    parts.push({ a: add(palm, ov, -half - 7), b: add(palm, ov, half + 7), r: 8, c: COL.finger, h: COL.fingerHi, bias: -1 });
    parts.push({ a: add(palm, ov, -half), b: add(p, ov, -half), r: 5, c: COL.finger, h: COL.fingerHi });
    parts.push({ a: add(palm, ov, half), b: add(p, ov, half), r: 5, c: COL.finger, h: COL.fingerHi });
    return parts;
  }

  // Projects the parts, far ones first.
  function projectParts(parts) {
    var A = new Float64Array(3), B = new Float64Array(3);
    var list = [];
    for (var i = 0; i < parts.length; i++) {
      var q = parts[i];
      var ka = proj(q.a[0], q.a[1], q.a[2], A, 0), kb = proj(q.b[0], q.b[1], q.b[2], B, 0);
      if (!ka || !kb) continue;
      list.push({ x1: A[0], y1: A[1], x2: B[0], y2: B[1], z: (A[2] + B[2]) / 2 + (q.bias || 0), w: q.r * (ka + kb), c: q.c, h: q.h });
    }
    list.sort(function (m, n) { return n.z - m.z; });
    return list;
  }
  function drawSolid(ctx, s) {
    ctx.lineCap = 'round';
    var w = Math.max(2, s.w);
    ctx.strokeStyle = 'rgba(20,28,38,0.55)';
    ctx.lineWidth = w + 2;
    ctx.beginPath(); ctx.moveTo(s.x1, s.y1); ctx.lineTo(s.x2, s.y2); ctx.stroke();
    ctx.strokeStyle = s.c;
    ctx.lineWidth = w;
    ctx.stroke();
    // a highlight along the upper side gives the link some roundness
    var dx = s.x2 - s.x1, dy = s.y2 - s.y1, l = Math.hypot(dx, dy);
    var nx = 0, ny = -1;
    if (l > 1e-6) { nx = -dy / l; ny = dx / l; if (ny > 0) { nx = -nx; ny = -ny; } }
    var off = w * 0.2;
    ctx.strokeStyle = s.h;
    ctx.lineWidth = Math.max(1, w * 0.28);
    ctx.beginPath(); ctx.moveTo(s.x1 + nx * off, s.y1 + ny * off); ctx.lineTo(s.x2 + nx * off, s.y2 + ny * off); ctx.stroke();
  }

  function drawShadow(ctx, parts) {
    var A = new Float64Array(3), B = new Float64Array(3);
    var W = view.cw, H = view.ch;
    if (shadowCanvas.width !== view.width || shadowCanvas.height !== view.height) { shadowCanvas.width = view.width; shadowCanvas.height = view.height; }
    sctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    sctx.clearRect(0, 0, W, H);
    sctx.lineCap = 'round';
    sctx.strokeStyle = '#1b2633';
    for (var i = 0; i < parts.length; i++) {
      var q = parts[i];
      var ka = proj(q.a[0], q.a[1], 0, A, 0), kb = proj(q.b[0], q.b[1], 0, B, 0);
      if (!ka || !kb) continue;
      sctx.lineWidth = Math.max(2, q.r * (ka + kb));
      sctx.beginPath(); sctx.moveTo(A[0], A[1]); sctx.lineTo(B[0], B[1]); sctx.stroke();
    }
    ctx.save();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.globalAlpha = 0.11;
    ctx.drawImage(shadowCanvas, 0, 0);
    ctx.restore();
  }

  // The base: a low cylinder on the table, drawn as the hull of its two rims and its top.
  function drawBase(ctx) {
    var R = 78, Hh = 26, n = 36, pts = [], top = [];
    for (var i = 0; i < n; i++) {
      var a = i / n * Math.PI * 2, x = R * Math.cos(a), y = R * Math.sin(a);
      if (!proj(x, y, 0, P, 0)) return;
      pts.push([P[0], P[1]]);
      proj(x, y, Hh, P, 0);
      pts.push([P[0], P[1]]);
      top.push([P[0], P[1]]);
    }
    var hull = convexHull(pts);
    ctx.beginPath();
    hull.forEach(function (p, k) { if (k) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
    ctx.closePath();
    ctx.fillStyle = '#4d5662'; ctx.fill();
    ctx.strokeStyle = 'rgba(20,28,38,0.6)'; ctx.lineWidth = 1; ctx.stroke();
    var eyeAbove = V.ortho ? V.f[2] < -0.01 : V.eye[2] > Hh;
    if (eyeAbove) {
      ctx.beginPath();
      top.forEach(function (p, k) { if (k) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
      ctx.closePath();
      ctx.fillStyle = '#6f7a86'; ctx.fill(); ctx.stroke();
    }
  }
  function convexHull(p) {
    p = p.slice().sort(function (a, b) { return a[0] - b[0] || a[1] - b[1]; });
    function cr(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
    var lo = [], up = [], i;
    for (i = 0; i < p.length; i++) { while (lo.length >= 2 && cr(lo[lo.length - 2], lo[lo.length - 1], p[i]) <= 0) lo.pop(); lo.push(p[i]); }
    for (i = p.length - 1; i >= 0; i--) { while (up.length >= 2 && cr(up[up.length - 2], up[up.length - 1], p[i]) <= 0) up.pop(); up.push(p[i]); }
    up.pop(); lo.pop();
    return lo.concat(up);
  }

  // A skeleton of the arm, for ghosts: its bones as pairs of points.
  function skeletonBones(ch, g) {
    var pts = ch.pts, out = [];
    for (var i = 0; i + 1 < pts.length - 2; i++) if (dist3(pts[i], pts[i + 1]) > 0.5) out.push([pts[i], pts[i + 1]]);
    var tip = ch.tip, p = org(tip), a = axis(tip, 2), o = axis(tip, 1);
    var palm = add(p, a, -42), half = gripperOpening(g) / 2;
    out.push([pts[pts.length - 3] || pts[0], palm]);
    out.push([add(palm, o, -half), add(palm, o, half)]);
    out.push([add(palm, o, -half), add(p, o, -half)]);
    out.push([add(palm, o, half), add(p, o, half)]);
    return out;
  }

  // A gripper-shaped outline at a pose (for targets the arm cannot reach).
  function drawToolAt(ctx, m, half) {
    var p = org(m), a = axis(m, 2), o = axis(m, 1);
    var palm = add(p, a, -42);
    ctx.beginPath();
    seg3(ctx, add(palm, a, -70), palm);
    seg3(ctx, add(palm, o, -half - 6), add(palm, o, half + 6));
    seg3(ctx, add(palm, o, -half), add(p, o, -half));
    seg3(ctx, add(palm, o, half), add(p, o, half));
    ctx.stroke();
  }

  function drawTriad(ctx, m, len, width) {
    var o = org(m);
    var cols = ['#e0362c', '#1f9d4a', '#2b62d9'];
    ctx.lineWidth = width;
    ctx.lineCap = 'round';
    for (var k = 0; k < 3; k++) {
      ctx.strokeStyle = cols[k];
      ctx.beginPath(); seg3(ctx, o, add(o, axis(m, k), len)); ctx.stroke();
    }
  }

  function haloText(ctx, text, x, y, color, font) {
    ctx.font = font || '11px ' + SANS;
    ctx.lineJoin = 'round';
    ctx.strokeStyle = 'rgba(255,255,255,0.92)';
    ctx.lineWidth = 3.5;
    ctx.strokeText(text, x, y);
    ctx.fillStyle = color || '#3f4b59';
    ctx.fillText(text, x, y);
  }
  var SANS = 'system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", Arial, sans-serif';
  var MONO = 'ui-monospace, Menlo, Consolas, "DejaVu Sans Mono", monospace';

  // ---------------------------------------------------------------- the view
  var pathScr = null;
  // At a sample's time, the sample as the trace gives it; between two, the
  // executed pose: each motor's counts as its runs have moved them.
  function atSample() { return !EX || Math.abs(nowT - tOf(cur)) < 1e-9; }
  function displayedPose() {
    if (!atSample()) {
      var c = EX.countsAt(nowT);
      return { links: EX.linksOf(c), g: EX.gripper && c[EX.gripper] != null ? c[EX.gripper] : num(S[cur].gripper, 0), counts: c };
    }
    return { links: S[cur].links_deg || [], g: num(S[cur].gripper, 0), counts: S[cur].counts || {} };
  }

  // Painter's order: the arm's parts are sorted by depth, and everything else
  // (path, frames, ghosts, targets) goes in between them by its own depth.
  function renderView() {
    var W = view.cw, H = view.ch, ctx = vctx;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    setupProjection(W, H);
    var edgeOn = V.ortho && Math.abs(V.f[2]) < 0.01;

    drawTable(ctx);
    var pose = displayedPose();
    var ch = fk(pose.links);
    var near = nearOf(cur);
    var parts = armParts(ch, pose.g, near);
    if (!edgeOn) drawShadow(ctx, parts);
    drawBase(ctx);
    if (show.path) drawPlanned(ctx);

    var solids = projectParts(parts);
    var D = solids.map(function (q) { return q.z; });
    var n = D.length;
    // how many solids lie beyond depth d (D is in decreasing order)
    function bucket(d) {
      var lo = 0, hi = n;
      while (lo < hi) { var mid = (lo + hi) >> 1; if (D[mid] > d) lo = mid + 1; else hi = mid; }
      return lo;
    }
    var over = [];
    for (var b = 0; b <= n; b++) over.push([]);
    function put(p, draw) { if (P3(p)) over[bucket(P[2])].push(draw); else over[0].push(draw); }
    if (show.frames) FRAMES.forEach(function (f) { var m = flat(f.pose); if (m) put(org(m), function () { drawFrame(ctx, m); }); });
    if (show.ghosts) ghostOverlays(put, ctx);
    currentTargetOverlay(put, ctx);
    failedOverlay(put, ctx);
    objectOverlays(put, ctx, ch.tip);
    put(org(ch.tip), function () { drawTipDrop(ctx, ch); });
    var pathB = show.path ? pathBuckets(bucket, n) : null;
    if (pathB) ghosts.forEach(function (gh) {
      var k = gh.sample;
      if (!planOk[k]) return;
      over[bucket(planScr[k * 3 + 2])].push(function () { drawMoveEnd(ctx, gh); });
    });

    for (b = 0; b <= n; b++) {
      if (pathB) drawPathBucket(ctx, pathB, b);
      for (var i = 0; i < over[b].length; i++) over[b][i]();
      if (b < n) drawSolid(ctx, solids[b]);
    }

    if (show.frames) drawFrameLabels(ctx);
    drawFailedLabel(ctx);
    drawGizmo(ctx, W, H);
    if (V.ortho) drawScaleBar(ctx, W, H);
  }

  function nearOf(i) {
    var out = [];
    var n = S[i].flags && S[i].flags.near_limit || [];
    for (var k = 0; k < NJ; k++) out.push(n.indexOf(J[k].name) >= 0);
    return out;
  }

  function drawTable(ctx) {
    var g = GRID;
    var below = V.ortho ? V.f[2] > 0.01 : V.eye[2] < 0;
    // the plane
    var c = [[g.x0, g.y0], [g.x1, g.y0], [g.x1, g.y1], [g.x0, g.y1]];
    var ok = true;
    ctx.beginPath();
    c.forEach(function (p, k) { if (!proj(p[0], p[1], 0, P, 0)) ok = false; if (k) ctx.lineTo(P[0], P[1]); else ctx.moveTo(P[0], P[1]); });
    ctx.closePath();
    if (ok && !(V.ortho && Math.abs(V.f[2]) < 0.01)) {
      ctx.fillStyle = below ? 'rgba(210,215,222,0.5)' : 'rgba(255,255,255,0.78)';
      ctx.fill();
    }
    if (V.ortho && Math.abs(V.f[2]) < 0.01) {
      // seen edge-on: the table is a line
      ctx.strokeStyle = '#aab3be'; ctx.lineWidth = 2;
      ctx.beginPath(); seg3(ctx, [g.x0, g.y0, 0], [g.x1, g.y1, 0]);
      var a = [g.x0, g.y1, 0], b = [g.x1, g.y0, 0];
      seg3(ctx, a, b); ctx.stroke();
      return;
    }
    var span = Math.max(g.x1 - g.x0, g.y1 - g.y0);
    var minor = span > 2400 ? 100 : 50;
    ctx.lineWidth = 1;
    ctx.strokeStyle = 'rgba(120,132,148,0.16)';
    ctx.beginPath();
    var x, y;
    for (x = g.x0; x <= g.x1; x += minor) if (x % 100) seg3(ctx, [x, g.y0, 0], [x, g.y1, 0]);
    for (y = g.y0; y <= g.y1; y += minor) if (y % 100) seg3(ctx, [g.x0, y, 0], [g.x1, y, 0]);
    ctx.stroke();
    ctx.strokeStyle = 'rgba(110,122,138,0.34)';
    ctx.beginPath();
    for (x = g.x0; x <= g.x1; x += 100) seg3(ctx, [x, g.y0, 0], [x, g.y1, 0]);
    for (y = g.y0; y <= g.y1; y += 100) seg3(ctx, [g.x0, y, 0], [g.x1, y, 0]);
    ctx.stroke();
    // the base frame's x and y on the table
    ctx.lineWidth = 2;
    ctx.strokeStyle = 'rgba(224,54,44,0.8)';
    ctx.beginPath(); seg3(ctx, [0, 0, 0.5], [Math.min(g.x1, 160), 0, 0.5]); ctx.stroke();
    ctx.strokeStyle = 'rgba(31,157,74,0.8)';
    ctx.beginPath(); seg3(ctx, [0, 0, 0.5], [0, Math.min(g.y1, 160), 0.5]); ctx.stroke();
  }

  // ---------------------------------------------------------------- the cell's objects
  // An object's pose at sample k: its last placement from k or before; a
  // carried one's is in the tip's frame (`tip`: the displayed tip).
  function objectPose(o, k, tip) {
    var path = Array.isArray(o.path) ? o.path : [], at = path[0] || null;
    for (var i = 0; i < path.length; i++) if (num(path[i].from_sample, 0) <= k) at = path[i];
    var m = at && flat(at.pose);
    if (!m) return null;
    return at.carried ? mul(tip, m) : m;
  }
  // The solid the world file gives and a box's openings, each as its
  // edges: a box's twelve, a cylinder's rims and four sides, a sphere's
  // three great circles.
  function drawObject(ctx, o, m, carried) {
    ctx.strokeStyle = carried ? COL.accent : (o.movable ? '#b5651d' : '#5b6b7c');
    ctx.lineWidth = carried ? 2 : 1.6;
    ctx.lineCap = 'round';
    var drawn = o.outline ? [o.outline].concat(Array.isArray(o.openings) ? o.openings : []) : (Array.isArray(o.parts) ? o.parts : []);
    drawn.forEach(function (part) {
      var pm = flat(part.pose);
      if (!pm) return;
      var w = mul(m, pm), sz = part.size || [0, 0, 0];
      var hx = num(sz[0], 0) / 2, hy = num(sz[1], 0) / 2, hz = num(sz[2], 0) / 2;
      function at(x, y, z) { return [w[0] * x + w[1] * y + w[2] * z + w[3], w[4] * x + w[5] * y + w[6] * z + w[7], w[8] * x + w[9] * y + w[10] * z + w[11]]; }
      ctx.beginPath();
      if (part.shape === 'box') {
        var c = [];
        for (var k = 0; k < 8; k++) c.push(at(k & 1 ? hx : -hx, k & 2 ? hy : -hy, k & 4 ? hz : -hz));
        [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]].forEach(function (e) { seg3(ctx, c[e[0]], c[e[1]]); });
      } else {
        var n = 24, rings = part.shape === 'cylinder' ? [[-hz, 'z'], [hz, 'z']] : [[0, 'z'], [0, 'x'], [0, 'y']];
        rings.forEach(function (r) {
          for (var i = 0; i < n; i++) {
            var a0 = i / n * 2 * Math.PI, a1 = (i + 1) / n * 2 * Math.PI;
            var p = function (a) {
              var u = hx * Math.cos(a), v = hx * Math.sin(a);
              return r[1] === 'z' ? at(u, v, r[0]) : r[1] === 'x' ? at(r[0], u, v) : at(u, r[0], v);
            };
            seg3(ctx, p(a0), p(a1));
          }
        });
        if (part.shape === 'cylinder') for (var q = 0; q < 4; q++) {
          var a = q * Math.PI / 2;
          seg3(ctx, at(hx * Math.cos(a), hx * Math.sin(a), -hz), at(hx * Math.cos(a), hx * Math.sin(a), hz));
        }
      }
      ctx.stroke();
    });
  }
  function objectOverlays(put, ctx, tip) {
    OBJECTS.forEach(function (o) {
      var m = objectPose(o, cur, tip);
      if (!m) return;
      var path = Array.isArray(o.path) ? o.path : [], carried = false;
      for (var i = 0; i < path.length; i++) if (num(path[i].from_sample, 0) <= cur) carried = !!path[i].carried;
      put(org(m), function () { drawObject(ctx, o, m, carried); });
    });
  }

  function drawFrame(ctx, m) {
    drawTriad(ctx, m, 36, 2.2);
    ctx.fillStyle = '#3f4b59';
    if (P3(org(m))) { ctx.beginPath(); ctx.arc(P[0], P[1], 2.5, 0, 7); ctx.fill(); }
  }
  // Frame names, each moved down until it is clear of those already placed.
  function drawFrameLabels(ctx) {
    ctx.textAlign = 'left';
    ctx.textBaseline = 'alphabetic';
    ctx.font = '600 11.5px ' + SANS;
    var placed = [];
    var items = [];
    for (var i = 0; i < FRAMES.length; i++) {
      var m = flat(FRAMES[i].pose);
      if (!m || !P3(org(m))) continue;
      items.push({ x: P[0] + 7, y: P[1] - 6, name: String(FRAMES[i].name) });
    }
    items.sort(function (a, b) { return a.y - b.y; });
    items.forEach(function (it) {
      var w = ctx.measureText(it.name).width, h = 13;
      var y = it.y;
      for (var tries = 0; tries < 12; tries++) {
        var hit = false;
        for (var k = 0; k < placed.length; k++) {
          var r = placed[k];
          if (it.x < r.x + r.w + 2 && it.x + w + 2 > r.x && y - h < r.y && y > r.y - r.h) { hit = true; y = r.y + h + 1; }
        }
        if (!hit) break;
      }
      placed.push({ x: it.x, y: y, w: w, h: h });
      if (Math.abs(y - it.y) > 3) {
        ctx.strokeStyle = 'rgba(63,75,89,0.35)'; ctx.lineWidth = 1;
        ctx.beginPath(); ctx.moveTo(it.x - 6, it.y + 6); ctx.lineTo(it.x - 1, y - 4); ctx.stroke();
      }
      haloText(ctx, it.name, it.x, y, '#2f3a47', '600 11.5px ' + SANS);
    });
  }
  // The path, projected once a frame. Segments that land on the same pixels as
  // one already kept (a program that repeats itself) are dropped, then the
  // rest are put in depth buckets (a counting sort).
  // The path is the executed one (ptXYZ, PT points); the straight line from
  // sample to sample is drawn under everything as a faint ghost (planScr).
  var pathOk = null, pathBk = null, pathOrder = null, pathCls = null, hashA = null, hashB = null, hashMask = 0;
  var planScr = null, planOk = null;
  var SKIP = 0xffff;
  function drawPlanned(ctx) {
    if (!planScr) { planScr = new Float64Array(NS * 3); planOk = new Uint8Array(NS); }
    for (var i = 0; i < NS; i++) planOk[i] = proj(pathXYZ[i * 3], pathXYZ[i * 3 + 1], pathXYZ[i * 3 + 2], planScr, i * 3) ? 1 : 0;
    if (!EX) return;
    ctx.save();
    ctx.strokeStyle = 'rgba(90,102,118,0.42)';
    ctx.lineWidth = 1;
    if (NS <= 5000) ctx.setLineDash([4, 3]);
    ctx.beginPath();
    for (i = 1; i < NS; i++) {
      if (!planOk[i] || !planOk[i - 1]) continue;
      if (i === 1 || !planOk[i - 2]) ctx.moveTo(planScr[i * 3 - 3], planScr[i * 3 - 2]);
      ctx.lineTo(planScr[i * 3], planScr[i * 3 + 1]);
    }
    ctx.stroke();
    ctx.restore();
  }
  function pathBuckets(bucket, n) {
    if (!pathScr) {
      pathScr = new Float64Array(PT * 3); pathOk = new Uint8Array(PT); pathBk = new Uint16Array(PT);
      pathOrder = new Uint32Array(PT); pathCls = new Uint8Array(PT);
      var size = 1024;
      while (size < PT * 2) size *= 2;
      hashMask = size - 1;
      hashA = [new Int32Array(size), new Int32Array(size), new Int32Array(size)];
      hashB = [new Int32Array(size), new Int32Array(size), new Int32Array(size)];
    }
    for (var c = 0; c < 3; c++) hashA[c].fill(-1);
    for (var i = 0; i < PT; i++) pathOk[i] = proj(ptXYZ[i * 3], ptXYZ[i * 3 + 1], ptXYZ[i * 3 + 2], pathScr, i * 3) ? 1 : 0;
    var start = new Uint32Array(n + 2);
    var kept = [0, 0, 0];
    var lastD = NaN, lastB = 0;
    var qa = 0, qPrev = pathKey(0);
    for (var k = 1; k < PT; k++) {
      qa = qPrev; qPrev = pathKey(k);
      var cls = errFlag[ptS[k]] ? 2 : (ptT[k] <= nowT + 1e-9 ? 1 : 0);
      pathCls[k] = cls;
      if (!pathOk[k] || !pathOk[k - 1] || qa === qPrev || !keep(cls, qa < qPrev ? qa : qPrev, qa < qPrev ? qPrev : qa)) { pathBk[k] = SKIP; continue; }
      kept[cls]++;
      var d = (pathScr[k * 3 - 1] + pathScr[k * 3 + 2]) / 2;
      // consecutive samples often share a depth band: skip the search then
      var bk = d === lastD ? lastB : bucket(d);
      lastD = d; lastB = bk;
      pathBk[k] = bk;
      start[bk + 1]++;
    }
    for (var b = 1; b <= n + 1; b++) start[b] += start[b - 1];
    var fill = start.slice(0, n + 1);
    for (k = 1; k < PT; k++) if (pathBk[k] !== SKIP) pathOrder[fill[pathBk[k]]++] = k;
    // many distinct segments: thin lines, which are much cheaper to draw
    return { start: start, thin: kept.map(function (v) { return v > 6000; }) };
  }
  // a sample's screen position to half a pixel, as one integer
  function pathKey(k) {
    var x = Math.round(pathScr[k * 3] * 2), y = Math.round(pathScr[k * 3 + 1] * 2);
    x = (x < -8192 ? -8192 : x > 24575 ? 24575 : x) + 8192;
    y = (y < -8192 ? -8192 : y > 24575 ? 24575 : y) + 8192;
    return x * 32768 + y;
  }
  function keep(cls, a, b) {
    var A = hashA[cls], B = hashB[cls];
    var h = (Math.imul(a, 0x9e3779b1) ^ Math.imul(b, 0x85ebca6b)) & hashMask;
    for (;;) {
      if (A[h] === -1) { A[h] = a; B[h] = b; return true; }
      if (A[h] === a && B[h] === b) return false;
      h = (h + 1) & hashMask;
    }
  }
  var PATH_STYLES = [['rgba(43,98,217,0.28)', 1.6], ['rgba(43,98,217,0.85)', 2.2], ['#d23a2e', 3.2]];
  function drawPathBucket(ctx, pb, b) {
    var s0 = pb.start[b], s1 = pb.start[b + 1];
    if (s0 === s1) return;
    // 0: still to come, 1: done, 2: error
    for (var cls = 0; cls < 3; cls++) {
      var thin = pb.thin[cls];
      ctx.lineJoin = thin ? 'miter' : 'round';
      ctx.lineCap = thin ? 'butt' : 'round';
      ctx.strokeStyle = PATH_STYLES[cls][0];
      ctx.lineWidth = thin ? 1 : PATH_STYLES[cls][1];
      ctx.beginPath();
      var prev = -2;
      for (var q = s0; q < s1; q++) {
        var k = pathOrder[q];
        if (pathCls[k] !== cls) continue;
        if (prev !== k - 1) ctx.moveTo(pathScr[(k - 1) * 3], pathScr[(k - 1) * 3 + 1]);
        ctx.lineTo(pathScr[k * 3], pathScr[k * 3 + 1]);
        prev = k;
      }
      ctx.stroke();
    }
  }
  // MOVE ends as dots (one per distinct pose)
  function drawMoveEnd(ctx, gh) {
    var k = gh.sample;
    ctx.fillStyle = gh.err ? COL.err : 'rgba(43,98,217,0.9)';
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = 1;
    ctx.beginPath(); ctx.arc(planScr[k * 3], planScr[k * 3 + 1], 2.8, 0, 7); ctx.fill(); ctx.stroke();
  }

  // Each ghost's bones go into the painter's order one by one.
  function ghostOverlays(put, ctx) {
    var curSeg = S[cur].segment;
    ghosts.forEach(function (gh) {
      if (!gh.chain) gh.chain = fk(S[gh.sample].links_deg || []);
      var isCur = gh.seg === curSeg && gh.sample !== cur;
      var style = gh.err ? 'rgba(210,58,46,0.45)' : (isCur ? 'rgba(43,98,217,0.55)' : 'rgba(96,110,130,0.26)');
      var width = isCur ? 3 : 2.2;
      skeletonBones(gh.chain, num(S[gh.sample].gripper, 0)).forEach(function (bone) {
        put([(bone[0][0] + bone[1][0]) / 2, (bone[0][1] + bone[1][1]) / 2, (bone[0][2] + bone[1][2]) / 2], function () {
          ctx.lineCap = 'round';
          ctx.strokeStyle = style;
          ctx.lineWidth = width;
          ctx.beginPath(); seg3(ctx, bone[0], bone[1]); ctx.stroke();
        });
      });
    });
  }

  function currentTargetOverlay(put, ctx) {
    var k = S[cur].segment;
    if (k == null || !SEG[k] || !SEG[k].target) return;
    if (FAILED && FAILED.segment === k) return;
    var m = flat(SEG[k].target);
    if (!m) return;
    put(org(m), function () { drawCurrentTarget(ctx, m, k); });
  }
  function drawCurrentTarget(ctx, m, k) {
    drawTriad(ctx, m, 22, 1.6);
    if (P3(org(m))) {
      ctx.strokeStyle = SEG[k].error ? COL.err : COL.accent;
      ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(P[0], P[1], 6, 0, 7); ctx.stroke();
    }
  }

  function drawTipDrop(ctx, ch) {
    var p = org(ch.tip);
    if (p[2] <= 0.5) return;
    ctx.setLineDash([3, 4]);
    ctx.strokeStyle = 'rgba(60,72,88,0.45)';
    ctx.lineWidth = 1;
    ctx.beginPath(); seg3(ctx, p, [p[0], p[1], 0]); ctx.stroke();
    ctx.setLineDash([]);
    if (proj(p[0], p[1], 0, P, 0)) {
      ctx.beginPath(); ctx.moveTo(P[0] - 4, P[1]); ctx.lineTo(P[0] + 4, P[1]); ctx.moveTo(P[0], P[1] - 4); ctx.lineTo(P[0], P[1] + 4); ctx.stroke();
    }
  }

  function failedFrom() {
    // where the arm was when the failing statement was reached
    if (!FAILED) return null;
    var k = FAILED.segment;
    var s = NS - 1;
    if (k != null && SEG[k]) s = num(SEG[k].first_sample, NS) - 1;
    for (var i = 0; i < DIAG.length; i++) if (DIAG[i].code === FAILED.code && DIAG[i].sample != null) { s = DIAG[i].sample - 1; break; }
    s = clamp(s, 0, NS - 1);
    return [pathXYZ[s * 3], pathXYZ[s * 3 + 1], pathXYZ[s * 3 + 2]];
  }

  function failedOverlay(put, ctx) {
    if (!FAILED) return;
    var m = flat(FAILED.pose);
    if (!m) return;
    put(org(m), function () { drawFailedGhost(ctx, m); });
  }
  function drawFailedGhost(ctx, m) {
    var p = org(m);
    var from = failedFrom();
    ctx.save();
    ctx.lineCap = 'round';
    ctx.setLineDash([6, 5]);
    ctx.strokeStyle = 'rgba(210,58,46,0.75)';
    ctx.lineWidth = 1.5;
    if (from) { ctx.beginPath(); seg3(ctx, from, p); ctx.stroke(); }
    ctx.setLineDash([]);
    ctx.strokeStyle = 'rgba(210,58,46,0.22)';
    ctx.lineWidth = 9;
    drawToolAt(ctx, m, 25);
    ctx.strokeStyle = COL.err;
    ctx.lineWidth = 2.4;
    drawToolAt(ctx, m, 25);
    if (p[2] > 1) {
      ctx.setLineDash([3, 4]); ctx.strokeStyle = 'rgba(210,58,46,0.6)'; ctx.lineWidth = 1;
      ctx.beginPath(); seg3(ctx, p, [p[0], p[1], 0]);
      for (var q = 0; q < 24; q++) seg3(ctx, [p[0] + 28 * Math.cos(q * Math.PI / 12), p[1] + 28 * Math.sin(q * Math.PI / 12), 0], [p[0] + 28 * Math.cos((q + 1) * Math.PI / 12), p[1] + 28 * Math.sin((q + 1) * Math.PI / 12), 0]);
      ctx.stroke(); ctx.setLineDash([]);
    }
    if (P3(p)) {
      ctx.fillStyle = COL.err;
      ctx.beginPath(); ctx.arc(P[0], P[1], 4.5, 0, 7); ctx.fill();
      ctx.strokeStyle = 'rgba(210,58,46,0.5)'; ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(P[0], P[1], 10, 0, 7); ctx.stroke();
    }
    ctx.restore();
  }
  // the message beside the failed target
  function drawFailedLabel(ctx) {
    if (!FAILED) return;
    var m = flat(FAILED.pose);
    if (!m || !P3(org(m))) return;
    var x = P[0], y = P[1];
    ctx.save();
    var seg = SEG[FAILED.segment];
    var head = (FAILED.code || 'error') + (seg && seg.line != null ? '  line ' + seg.line : '') + (seg && seg.text ? '  ' + seg.text : '');
    var lines = wrap(ctx, String(FAILED.message || ''), 250, '12px ' + SANS);
    ctx.font = '600 12px ' + MONO;
    var w = Math.max(ctx.measureText(head).width, 0);
    ctx.font = '12px ' + SANS;
    lines.forEach(function (l) { w = Math.max(w, ctx.measureText(l).width); });
    w += 18;
    var h = 24 + lines.length * 16;
    var bx = x + 18, by = y - h / 2;
    if (bx + w > V.W - 8) { bx = x - w / 2; by = y - h - 22; }
    if (by < 64) { by = y + 22; }
    bx = clamp(bx, 8, Math.max(8, V.W - 8 - w));
    by = clamp(by, 8, Math.max(8, V.H - 8 - h));
    ctx.fillStyle = 'rgba(255,255,255,0.96)';
    ctx.strokeStyle = 'rgba(210,58,46,0.7)';
    ctx.lineWidth = 1;
    roundRect(ctx, bx, by, w, h, 6); ctx.fill(); ctx.stroke();
    ctx.fillStyle = COL.err;
    ctx.fillRect(bx, by + 4, 3, h - 8);
    ctx.textAlign = 'left';
    ctx.textBaseline = 'alphabetic';
    ctx.font = '600 12px ' + MONO;
    ctx.fillText(head, bx + 11, by + 17);
    ctx.font = '12px ' + SANS;
    ctx.fillStyle = '#2f3a47';
    lines.forEach(function (l, i) { ctx.fillText(l, bx + 11, by + 34 + i * 16); });
    ctx.restore();
  }
  function wrap(ctx, text, width, font) {
    ctx.font = font;
    var words = text.split(/\s+/), out = [], line = '';
    words.forEach(function (w) {
      var t = line ? line + ' ' + w : w;
      if (line && ctx.measureText(t).width > width) { out.push(line); line = w; } else line = t;
    });
    if (line) out.push(line);
    return out.slice(0, 4);
  }
  function roundRect(ctx, x, y, w, h, r) {
    ctx.beginPath();
    ctx.moveTo(x + r, y); ctx.lineTo(x + w - r, y); ctx.quadraticCurveTo(x + w, y, x + w, y + r);
    ctx.lineTo(x + w, y + h - r); ctx.quadraticCurveTo(x + w, y + h, x + w - r, y + h);
    ctx.lineTo(x + r, y + h); ctx.quadraticCurveTo(x, y + h, x, y + h - r);
    ctx.lineTo(x, y + r); ctx.quadraticCurveTo(x, y, x + r, y);
    ctx.closePath();
  }

  function drawGizmo(ctx, W, H) {
    var cx = 38, cy = H - 40, L = 22;
    var names = ['x', 'y', 'z'], cols = ['#e0362c', '#1f9d4a', '#2b62d9'];
    var items = [];
    for (var k = 0; k < 3; k++) {
      var d = [0, 0, 0]; d[k] = 1;
      var sx = d[0] * V.r[0] + d[1] * V.r[1] + d[2] * V.r[2];
      var sy = d[0] * V.u[0] + d[1] * V.u[1] + d[2] * V.u[2];
      var sz = d[0] * V.f[0] + d[1] * V.f[1] + d[2] * V.f[2];
      items.push({ k: k, x: cx + sx * L, y: cy - sy * L, z: sz });
    }
    ctx.fillStyle = 'rgba(255,255,255,0.7)';
    ctx.beginPath(); ctx.arc(cx, cy, L + 10, 0, 7); ctx.fill();
    items.sort(function (a, b) { return b.z - a.z; });
    ctx.lineCap = 'round';
    items.forEach(function (it) {
      ctx.strokeStyle = cols[it.k]; ctx.lineWidth = 2.2;
      ctx.beginPath(); ctx.moveTo(cx, cy); ctx.lineTo(it.x, it.y); ctx.stroke();
      var dx = it.x - cx, dy = it.y - cy, l = Math.hypot(dx, dy);
      if (l > 4) {
        ctx.fillStyle = cols[it.k];
        ctx.font = '600 11px ' + SANS; ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
        ctx.fillText(names[it.k], cx + dx / l * (l + 8), cy + dy / l * (l + 8));
      }
    });
    ctx.textAlign = 'left'; ctx.textBaseline = 'alphabetic';
    var label = cam.mode === 'persp' ? 'Perspective' : BASES[cam.mode].name + '   ' + BASES[cam.mode].axes;
    haloText(ctx, label, cx + L + 18, cy + 4, '#3f4b59', '600 12px ' + SANS);
  }

  function drawScaleBar(ctx, W, H) {
    var mm = [10, 20, 50, 100, 200, 500, 1000].filter(function (v) { return v * V.s <= 140; }).pop() || 10;
    var px = mm * V.s, x = W - 24 - px, y = H - 30;
    ctx.strokeStyle = '#3f4b59'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x, y - 4); ctx.lineTo(x, y); ctx.lineTo(x + px, y); ctx.lineTo(x + px, y - 4); ctx.stroke();
    ctx.textAlign = 'center';
    haloText(ctx, mm + ' mm', x + px / 2, y - 7, '#3f4b59', '11px ' + SANS);
    ctx.textAlign = 'left';
  }

  // ---------------------------------------------------------------- the plot
  var PL = { left: 104, right: 14, top: 8, bottom: 20 };
  function plotX(t, W) { return PL.left + (T_END > 0 ? t / T_END : 0) * (W - PL.left - PL.right); }
  function stripOf(j, H) {
    var h = (H - PL.top - PL.bottom) / NJ;
    return { y0: PL.top + j * h + 2, y1: PL.top + (j + 1) * h - 2 };
  }
  function jointRange(j) {
    var lo = num(J[j].min_deg, -180), hi = num(J[j].max_deg, 180);
    if (hi <= lo) { lo = -180; hi = 180; }
    var pad = 0.1 * (hi - lo);
    return { lo: lo, hi: hi, v0: lo - pad, v1: hi + pad };
  }
  function buildPlotBase() {
    var W = plot.cw, H = plot.ch;
    var key = W + 'x' + H + '@' + dpr;
    if (key === plotBaseKey) return;
    plotBaseKey = key;
    plotBase.width = plot.width; plotBase.height = plot.height;
    var ctx = plotBase.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    var x0 = PL.left, x1 = W - PL.right;
    ctx.font = '11px ' + SANS;
    for (var j = 0; j < NJ; j++) {
      var st = stripOf(j, H), R = jointRange(j);
      var yv = function (v) { return st.y1 - (v - R.v0) / (R.v1 - R.v0) * (st.y1 - st.y0); };
      ctx.fillStyle = '#f6f8fa';
      ctx.fillRect(x0, st.y0, x1 - x0, st.y1 - st.y0);
      // beyond the limits
      ctx.fillStyle = '#f9d9d5';
      ctx.fillRect(x0, yv(R.hi), x1 - x0, yv(R.v1) - yv(R.hi));
      ctx.fillRect(x0, yv(R.v0), x1 - x0, yv(R.lo) - yv(R.v0));
      // the near-limit bands (5 % of the range)
      var b = 0.05 * (R.hi - R.lo);
      ctx.fillStyle = '#fcebe8';
      ctx.fillRect(x0, yv(R.hi), x1 - x0, yv(R.hi - b) - yv(R.hi));
      ctx.fillRect(x0, yv(R.lo + b), x1 - x0, yv(R.lo) - yv(R.lo + b));
      if (R.lo < 0 && R.hi > 0) {
        ctx.strokeStyle = 'rgba(110,122,138,0.35)'; ctx.lineWidth = 1; ctx.setLineDash([2, 3]);
        ctx.beginPath(); ctx.moveTo(x0, Math.round(yv(0)) + 0.5); ctx.lineTo(x1, Math.round(yv(0)) + 0.5); ctx.stroke(); ctx.setLineDash([]);
      }
      // label
      ctx.fillStyle = PALETTE[j % PALETTE.length];
      ctx.fillRect(8, (st.y0 + st.y1) / 2 - 4, 8, 8);
      ctx.fillStyle = '#2f3a47'; ctx.font = '600 11px ' + SANS; ctx.textBaseline = 'middle';
      ctx.fillText(String(J[j].name), 20, (st.y0 + st.y1) / 2 - (st.y1 - st.y0 > 26 ? 6 : 0));
      if (st.y1 - st.y0 > 26) {
        ctx.fillStyle = '#7b8594'; ctx.font = '10px ' + SANS;
        ctx.fillText(fmtDeg0(R.lo) + ' \u2026 ' + fmtDeg0(R.hi) + '\u00b0', 20, (st.y0 + st.y1) / 2 + 7);
      }
    }
    // errors
    errRanges.forEach(function (r) {
      var a = plotX(tOf(Math.max(0, r[0] - 1)), W), b = plotX(tOf(r[1]), W);
      ctx.fillStyle = 'rgba(210,58,46,0.14)';
      ctx.fillRect(a, PL.top, Math.max(2, b - a), H - PL.top - PL.bottom);
    });
    // statement boundaries, when there are few
    if (SEG.length && SEG.length <= 150) {
      ctx.strokeStyle = 'rgba(110,122,138,0.18)'; ctx.lineWidth = 1;
      ctx.beginPath();
      for (var k = 0; k < SEG.length; k++) {
        var x = Math.round(plotX(tOf(Math.max(0, segFirst(k) - 1)), W)) + 0.5;
        ctx.moveTo(x, PL.top); ctx.lineTo(x, H - PL.bottom);
      }
      ctx.stroke();
    }
    // the angles: as executed (ptL, on the executed time), over the line
    // from sample to sample, faint
    var cols = Math.max(1, Math.ceil(x1 - x0));
    for (j = 0; j < NJ; j++) {
      var st2 = stripOf(j, H), R2 = jointRange(j);
      var sc = (st2.y1 - st2.y0) / (R2.v1 - R2.v0);
      var yOf = function (v) { return st2.y1 - (v - R2.v0) * sc; };
      ctx.save();
      ctx.beginPath(); ctx.rect(x0, st2.y0, x1 - x0, st2.y1 - st2.y0); ctx.clip();
      ctx.lineJoin = 'round';
      if (EX) {
        ctx.strokeStyle = 'rgba(90,102,118,0.38)'; ctx.lineWidth = 1;
        var jj = j;
        plotSeries(ctx, NS, tOf, function (i) { return num((S[i].links_deg || [])[jj], 0); }, W, x0, cols, yOf);
      }
      ctx.strokeStyle = PALETTE[j % PALETTE.length];
      ctx.lineWidth = 1.6;
      var jn = j;
      plotSeries(ctx, PT, function (i) { return ptT[i]; }, function (i) { return ptL[i * NJ + jn]; }, W, x0, cols, yOf);
      ctx.restore();
    }
    // time axis
    var ticks = timeTicks(T_END, (x1 - x0) / 80);
    ctx.fillStyle = '#6c7787'; ctx.font = '10.5px ' + SANS; ctx.textBaseline = 'alphabetic'; ctx.textAlign = 'center';
    ctx.strokeStyle = 'rgba(110,122,138,0.45)'; ctx.lineWidth = 1;
    ctx.beginPath();
    ticks.forEach(function (t) {
      var x = Math.round(plotX(t, W)) + 0.5;
      ctx.moveTo(x, H - PL.bottom); ctx.lineTo(x, H - PL.bottom + 4);
    });
    ctx.stroke();
    ticks.forEach(function (t, i) {
      var x = plotX(t, W);
      if (i === ticks.length - 1 && x > x1 - 20) ctx.textAlign = 'right';
      ctx.fillText(fmtTick(t, T_END), x, H - 5);
    });
    ctx.textAlign = 'left';
  }
  // One series over time, n points (time tAt(i), value vAt(i)); binned to
  // a column's minimum and maximum when there are many more than columns.
  function plotSeries(ctx, n, tAt, vAt, W, x0, cols, yOf) {
    ctx.beginPath();
    if (n <= cols * 3) {
      for (var i = 0; i < n; i++) {
        var px = plotX(tAt(i), W), py = yOf(vAt(i));
        if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py);
      }
      ctx.stroke();
      return;
    }
    var mn = new Float64Array(cols + 1).fill(Infinity), mx = new Float64Array(cols + 1).fill(-Infinity);
    var fi = new Float64Array(cols + 1), la = new Float64Array(cols + 1);
    for (i = 0; i < n; i++) {
      var v = vAt(i);
      var c = clamp(Math.floor(plotX(tAt(i), W) - x0), 0, cols);
      if (mn[c] === Infinity) fi[c] = v;
      if (v < mn[c]) mn[c] = v;
      if (v > mx[c]) mx[c] = v;
      la[c] = v;
    }
    var started = false;
    for (c = 0; c <= cols; c++) {
      if (mn[c] === Infinity) continue;
      var xx = x0 + c + 0.5;
      if (started) ctx.lineTo(xx, yOf(fi[c])); else ctx.moveTo(xx, yOf(fi[c]));
      started = true;
      ctx.lineTo(xx, yOf(mn[c]));
      ctx.lineTo(xx, yOf(mx[c]));
      ctx.lineTo(xx, yOf(la[c]));
    }
    ctx.stroke();
  }
  function timeTicks(end, maxTicks) {
    if (!(end > 0)) return [0];
    var steps = [0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 30, 60, 120, 300, 600, 900, 1800, 3600, 7200, 14400, 28800, 86400];
    var st = steps[steps.length - 1];
    for (var i = 0; i < steps.length; i++) if (end / steps[i] <= Math.max(1, maxTicks)) { st = steps[i]; break; }
    var out = [];
    for (var t = 0; t <= end + 1e-9; t += st) out.push(Math.round(t * 1000) / 1000);
    return out;
  }
  function fmtTick(t, end) {
    if (end < 60) return (t % 1 ? t.toFixed(1) : t.toFixed(0)) + ' s';
    var h = Math.floor(t / 3600), m = Math.floor(t / 60) % 60, s = Math.round(t % 60);
    if (end >= 3600) return h + ':' + pad2(m) + (s ? ':' + pad2(s) : '');
    return m + ':' + pad2(s);
  }
  function pad2(v) { return v < 10 ? '0' + v : '' + v; }

  function renderPlot() {
    sizeCanvas(plot);
    buildPlotBase();
    var W = plot.cw, H = plot.ch, ctx = pctx;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, plot.width, plot.height);
    ctx.drawImage(plotBase, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    var x = Math.round(plotX(nowT, W)) + 0.5;
    ctx.strokeStyle = errFlag[cur] ? COL.err : '#1d2733';
    ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(x, PL.top - 2); ctx.lineTo(x, H - PL.bottom); ctx.stroke();
    var pose = displayedPose();
    var near = nearOf(cur);
    for (var j = 0; j < NJ; j++) {
      var st = stripOf(j, H), R = jointRange(j);
      var v = num(pose.links[j], 0);
      var y = st.y1 - (v - R.v0) / (R.v1 - R.v0) * (st.y1 - st.y0);
      ctx.fillStyle = near[j] ? COL.err : PALETTE[j % PALETTE.length];
      ctx.strokeStyle = '#fff'; ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(x, clamp(y, st.y0, st.y1), 3.5, 0, 7); ctx.fill(); ctx.stroke();
      var txt = fmtDeg(v) + '\u00b0';
      ctx.font = '600 10.5px ' + MONO;
      var tw = ctx.measureText(txt).width;
      var tx = x + 7 + tw > W - PL.right ? x - 7 - tw : x + 7;
      ctx.textBaseline = 'middle';
      haloText(ctx, txt, tx, clamp(y, st.y0 + 6, st.y1 - 6), near[j] ? COL.err : '#2f3a47', '600 10.5px ' + MONO);
    }
    ctx.textBaseline = 'alphabetic';
  }

  // ---------------------------------------------------------------- the timeline
  var TR = { pad: 10 };
  function trackX(t) { var W = track.cw; return TR.pad + (T_END > 0 ? t / T_END : 0) * (W - 2 * TR.pad); }
  function renderTrack() {
    sizeCanvas(track);
    var W = track.cw, H = track.ch, ctx = tctx;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    var y = H / 2, x0 = TR.pad, x1 = W - TR.pad;
    ctx.fillStyle = '#e1e6ed';
    roundRect(ctx, x0 - 3, y - 3, x1 - x0 + 6, 6, 3); ctx.fill();
    var xc = trackX(nowT);
    ctx.fillStyle = '#8fb0ee';
    roundRect(ctx, x0 - 3, y - 3, Math.max(6, xc - x0 + 3), 6, 3); ctx.fill();
    // statement boundaries
    if (SEG.length > 1 && SEG.length <= 300 && (x1 - x0) / SEG.length > 3) {
      ctx.fillStyle = '#ffffff';
      for (var k = 1; k < SEG.length; k++) {
        var bx = Math.round(trackX(tOf(Math.max(0, segFirst(k) - 1))));
        ctx.fillRect(bx, y - 3, 1, 6);
      }
    }
    nearRanges.forEach(function (r) {
      var a = trackX(tOf(Math.max(0, r[0] - 1))), b = trackX(tOf(r[1]));
      ctx.fillStyle = '#e8a317';
      ctx.fillRect(a, y + 5, Math.max(2, b - a), 3);
    });
    errRanges.forEach(function (r) {
      var a = trackX(tOf(Math.max(0, r[0] - 1))), b = trackX(tOf(r[1]));
      ctx.fillStyle = COL.err;
      roundRect(ctx, a, y - 5, Math.max(3, b - a), 10, 2); ctx.fill();
    });
    ctx.fillStyle = '#fff';
    ctx.strokeStyle = errFlag[cur] ? COL.err : COL.accent;
    ctx.lineWidth = 2.5;
    ctx.beginPath(); ctx.arc(xc, y, 7, 0, 7); ctx.fill(); ctx.stroke();
    track.setAttribute('aria-valuemax', String(NS - 1));
    track.setAttribute('aria-valuenow', String(cur));
  }

  // ---------------------------------------------------------------- the panel
  var ui = {};
  function fmt(v, d) {
    if (!isFinite(v)) return '\u2013';
    var s = v.toFixed(d);
    if (/^-0\.?0*$/.test(s)) s = s.slice(1);
    return s.charAt(0) === '-' ? '\u2212' + s.slice(1) : s;
  }
  function fmtDeg(v) { return fmt(v, 1); }
  function fmtDeg0(v) { return fmt(v, 0); }
  function fmtTime(t) {
    if (T_END < 60) return t.toFixed(2) + ' s';
    var h = Math.floor(t / 3600), m = Math.floor(t / 60) % 60, s = t % 60;
    var ss = (s < 10 ? '0' : '') + s.toFixed(1);
    return (h ? h + ':' + pad2(m) : m) + ':' + ss;
  }

  function buildPanel() {
    var name = SRC.name || 'trace';
    $('prog-name').textContent = name;
    $('robot-name').textContent = (robot.name ? robot.name : '') + (robot.controller && robot.controller.kind ? ' \u00b7 ' + robot.controller.kind : '');
    doc.title = name + ' \u2014 rhino simulator';
    $('time-end').textContent = fmtTime(T_END);
    $('sample-end').textContent = String(NS - 1);

    // links
    var box = $('links');
    ui.links = [];
    for (var j = 0; j < NJ; j++) {
      var R = jointRange(j), span = R.hi - R.lo;
      var row = el('div', 'link');
      row.title = J[j].name + ': ' + fmtDeg0(R.lo) + '\u00b0 to ' + fmtDeg0(R.hi) + '\u00b0';
      var nm = el('span', 'name', J[j].name);
      var val = el('span', 'val', '0');
      var bar = el('div', 'bar');
      var lo = el('i', 'band lo'), hi = el('i', 'band hi');
      lo.style.width = hi.style.width = '5%';
      bar.appendChild(lo); bar.appendChild(hi);
      var zp = clamp((0 - R.lo) / span, 0, 1) * 100;
      var zero = el('i', 'zero'); zero.style.left = zp + '%';
      var fill = el('i', 'fill'), knob = el('i', 'knob');
      bar.appendChild(zero); bar.appendChild(fill); bar.appendChild(knob);
      row.appendChild(nm); row.appendChild(val); row.appendChild(bar);
      box.appendChild(row);
      ui.links.push({ row: row, val: val, fill: fill, knob: knob, lo: R.lo, span: span, zp: zp });
    }

    // motors
    var roles = {};
    (robot.motors || []).forEach(function (m, i) { if (m && m.motor != null && J[i]) roles[letter(m.motor)] = J[i].name; });
    if (GRIP && GRIP.motor != null) roles[letter(GRIP.motor)] = 'gripper';
    var keys = {};
    Object.keys(LIMITS).forEach(function (k) { keys[k] = 1; });
    Object.keys(S[0].counts || {}).forEach(function (k) { keys[k] = 1; });
    var letters = Object.keys(keys).sort();
    var mbox = $('motors');
    ui.motors = [];
    letters.forEach(function (L) {
      var c = el('div', 'motor');
      var lim = LIMITS[L];
      c.title = 'motor ' + L + (roles[L] ? ' (' + roles[L] + ')' : '') + (lim ? ': ' + lim.min + ' to ' + lim.max + ' counts' : '');
      c.appendChild(el('span', 'letter', L));
      var cnt = el('div', 'cnt');
      var v = el('span', null, '0');
      cnt.appendChild(v);
      cnt.appendChild(el('span', 'role', roles[L] || ''));
      c.appendChild(cnt);
      var mb = el('div', 'mbar'), knob = el('i');
      mb.appendChild(knob);
      c.appendChild(mb);
      mbox.appendChild(c);
      ui.motors.push({ L: L, box: c, v: v, knob: knob, lim: lim });
    });

    // gripper
    var g = $('gripper');
    if (GRIP) {
      var svgNS = 'http://www.w3.org/2000/svg';
      var svg = doc.createElementNS(svgNS, 'svg');
      svg.setAttribute('viewBox', '0 0 44 22');
      var palm = doc.createElementNS(svgNS, 'rect');
      palm.setAttribute('x', '4'); palm.setAttribute('y', '2'); palm.setAttribute('width', '36'); palm.setAttribute('height', '4'); palm.setAttribute('rx', '1.5'); palm.setAttribute('fill', '#6b7787');
      svg.appendChild(palm);
      var f1 = doc.createElementNS(svgNS, 'rect'), f2 = doc.createElementNS(svgNS, 'rect');
      [f1, f2].forEach(function (f) { f.setAttribute('y', '5'); f.setAttribute('width', '4'); f.setAttribute('height', '16'); f.setAttribute('rx', '1.5'); f.setAttribute('fill', '#48515d'); svg.appendChild(f); });
      g.appendChild(svg);
      var gt = el('div', 'gtext');
      var gb = el('b', null, '0');
      gt.appendChild(doc.createTextNode('gripper '));
      gt.appendChild(gb);
      var gs = el('span', 'dim', '');
      gt.appendChild(gs);
      g.appendChild(gt);
      ui.grip = { f1: f1, f2: f2, b: gb, s: gs };
    }

    buildDiagnostics();
    buildListing();
  }
  function letter(m) { return typeof m === 'number' ? String.fromCharCode(65 + m) : String(m); }

  function buildDiagnostics() {
    var list = $('diag-list');
    var chip = $('status');
    var nErr = 0, nWarn = 0;
    DIAG.forEach(function (d) { if (d.severity === 'error') nErr++; else if (d.severity === 'warning') nWarn++; });
    if (!DIAG.length) {
      list.appendChild(el('li', 'none', '\u2713 No diagnostics: the program ran to its end.'));
      chip.textContent = '\u2713 no errors';
      chip.className = 'chip ok';
    } else {
      chip.textContent = nErr ? nErr + (nErr === 1 ? ' error' : ' errors') + (nWarn ? ', ' + nWarn + ' warning' + (nWarn === 1 ? '' : 's') : '')
        : nWarn + (nWarn === 1 ? ' warning' : ' warnings');
      chip.className = 'chip ' + (nErr ? 'bad' : 'warn');
      chip.addEventListener('click', function () { jumpDiag(0); });
      DIAG.slice(0, 200).forEach(function (d, i) {
        var li = el('li', d.severity || 'error');
        li.appendChild(el('span', 'code', d.code || d.severity || 'note'));
        li.appendChild(el('span', 'msg', d.message || ''));
        var where = [];
        if (d.line != null) where.push('line ' + d.line);
        if (d.sample != null) where.push('#' + d.sample);
        li.appendChild(el('span', 'where', where.join(' ')));
        li.title = 'Go to ' + (where.join(', ') || 'it');
        li.addEventListener('click', function () { jumpDiag(i); });
        list.appendChild(li);
      });
      if (DIAG.length > 200) list.appendChild(el('li', 'more', '\u2026 and ' + (DIAG.length - 200) + ' more'));
    }
  }
  function jumpDiag(i) {
    var d = DIAG[i];
    if (!d) return;
    var s = null;
    if (d.sample != null) s = d.sample;
    else if (d.line != null && lineSegs[d.line]) s = segFirst(lineSegs[d.line][0]);
    if (s != null) go(clamp(s, 0, NS - 1));
  }

  function buildListing() {
    var box = $('listing');
    $('src-name').textContent = SRC.name || 'Program';
    var lines = LINES;
    var lineNo = function (i) { return i + 1; };
    if (!lines.length && SEG.length) {
      // no source: list the statements as the segments name them
      var seen = {};
      lines = [];
      SEG.forEach(function (g) { if (g.line != null && !seen[g.line]) { seen[g.line] = 1; lines[g.line - 1] = g.text || ''; } });
      for (var q = 0; q < lines.length; q++) if (lines[q] == null) lines[q] = '';
    }
    var msgs = {};
    DIAG.forEach(function (d) { if (d.line != null) (msgs[d.line] || (msgs[d.line] = [])).push(d); });
    ui.lineEls = {};
    var frag = doc.createDocumentFragment();
    var runCount = 0;
    for (var i = 0; i < lines.length; i++) {
      var n = lineNo(i);
      var row = el('div', 'ln');
      row.setAttribute('role', 'listitem');
      row.dataset.line = n;
      row.appendChild(el('span', 'no', String(n)));
      row.appendChild(el('span', 'tx', String(lines[i])));
      var segs = lineSegs[n];
      if (segs) {
        runCount++;
        row.classList.add('run');
        row.title = segs.length > 1 ? 'Runs ' + segs.length + ' times; click to go to its next run' : 'Click to go to this statement';
        if (segs.length > 1) row.appendChild(el('span', 'times', '\u00d7' + segs.length));
        for (var k = 0; k < Math.min(segs.length, 64); k++) if (SEG[segs[k]].error) { row.classList.add('err'); break; }
      } else if (/\S/.test(String(lines[i])) && !/^\s*[;#]/.test(String(lines[i]))) {
        row.classList.add('idle');
      }
      if (msgs[n]) row.classList.add(msgs[n].some(function (d) { return d.severity === 'error'; }) ? 'err' : 'warnln');
      frag.appendChild(row);
      ui.lineEls[n] = row;
      (msgs[n] || []).slice(0, 5).forEach(function (d) {
        var m = el('div', 'ln-msg ' + (d.severity || 'error'));
        m.appendChild(el('b', null, (d.code || '') + ' '));
        m.appendChild(doc.createTextNode(d.message || ''));
        frag.appendChild(m);
      });
    }
    box.appendChild(frag);
    $('src-info').textContent = SEG.length + (SEG.length === 1 ? ' statement run' : ' statements run') + (T.cycle_start != null ? ', cycling from ' + T.cycle_start : '');
    box.addEventListener('click', function (e) {
      var row = e.target.closest ? e.target.closest('.ln') : null;
      if (!row) return;
      var n = +row.dataset.line;
      var segs = lineSegs[n];
      if (!segs) return;
      // the line's first run; clicking again while in a run goes on to its next one
      var curSeg = S[cur].segment;
      var idx = segs.indexOf(curSeg);
      var target = idx >= 0 && idx + 1 < segs.length ? segs[idx + 1] : segs[0];
      go(segFirst(target));
    });
  }

  var lastLineEl = null;
  function updatePanel() {
    var s = S[cur];
    var pose = displayedPose();
    var L = pose.links;
    var near = nearOf(cur);
    for (var j = 0; j < NJ; j++) {
      var u = ui.links[j], v = num(L[j], 0);
      var p = clamp((v - u.lo) / u.span, 0, 1) * 100;
      u.val.textContent = fmtDeg(v);
      u.knob.style.left = p + '%';
      u.fill.style.left = Math.min(p, u.zp) + '%';
      u.fill.style.width = Math.abs(p - u.zp) + '%';
      u.row.classList.toggle('near', near[j]);
    }
    var ch = fk(L);
    var m = ch.tip;
    $('tip-x').textContent = fmt(m[3], 2);
    $('tip-y').textContent = fmt(m[7], 2);
    $('tip-z').textContent = fmt(m[11], 2);
    var ids = ['n', 'o', 'a'], ax = ['x', 'y', 'z'];
    for (var c = 0; c < 3; c++) for (var r = 0; r < 3; r++) $(ids[c] + '-' + ax[r]).textContent = fmt(m[r * 4 + c], 3);

    var counts = pose.counts;
    ui.motors.forEach(function (mo) {
      var v = counts[mo.L];
      mo.v.textContent = v == null ? '\u2013' : fmt(v, 0);
      var out = false;
      if (mo.lim && v != null && mo.lim.max > mo.lim.min) {
        mo.knob.style.left = clamp((v - mo.lim.min) / (mo.lim.max - mo.lim.min), 0, 1) * 100 + '%';
        out = v < mo.lim.min || v > mo.lim.max;
      } else mo.knob.style.left = '50%';
      mo.box.classList.toggle('out', out);
    });
    if (ui.grip) {
      var g = Math.round(pose.g);
      var o = num(GRIP.open_counts, 0), cmax = num(GRIP.max_close_counts, 100);
      var frac = cmax === o ? 0 : clamp((g - o) / (cmax - o), 0, 1);
      ui.grip.b.textContent = fmt(g, 0);
      ui.grip.s.textContent = frac <= 0 ? '  open' : '  ' + Math.round(frac * 100) + '% closed \u00b7 ' + fmt(gripperOpening(g), 0) + ' mm';
      var gap = 4 + 24 * (1 - frac);
      ui.grip.f1.setAttribute('x', String(22 - gap / 2 - 4));
      ui.grip.f2.setAttribute('x', String(22 + gap / 2));
    }

    // listing
    var line = s.line;
    var le = line != null ? ui.lineEls[line] : null;
    if (lastLineEl !== le) {
      if (lastLineEl) lastLineEl.classList.remove('cur');
      if (le) { le.classList.add('cur'); scrollIntoList(le); }
      lastLineEl = le;
    }

    // readouts and the statement
    $('time-now').textContent = fmtTime(nowT);
    $('sample-now').textContent = String(cur);
    var info = $('view-info');
    info.textContent = '';
    var k = s.segment;
    var g2 = k != null ? SEG[k] : null;
    if (g2) {
      var d1 = el('div', 'stmt');
      d1.appendChild(el('span', 'kind', g2.kind || 'segment'));
      d1.appendChild(doc.createTextNode((g2.line != null ? g2.line + '  ' : '') + (g2.text || '')));
      info.appendChild(d1);
      var within = cur - num(g2.first_sample, cur) + 1;
      info.appendChild(el('div', null, 'statement ' + (k + 1) + ' of ' + SEG.length + '  \u00b7  sample ' + within + ' of ' + num(g2.samples, 0) + ' in it'));
    } else {
      var d0 = el('div', 'stmt');
      d0.appendChild(el('span', 'kind', 'start'));
      d0.appendChild(doc.createTextNode('start pose'));
      info.appendChild(d0);
      info.appendChild(el('div', null, SEG.length + ' statements, ' + (NS - 1) + ' samples, ' + fmtTime(T_END)));
    }
    var ve = $('view-err');
    var err = s.flags && s.flags.error;
    if (err) {
      ve.textContent = '';
      ve.appendChild(el('b', null, (err.code || 'error') + ' '));
      ve.appendChild(doc.createTextNode(err.message || ''));
      ve.hidden = false;
    } else ve.hidden = true;
  }
  function scrollIntoList(le) {
    var box = $('listing');
    var top = le.offsetTop - box.offsetTop, h = le.offsetHeight;
    var next = le.nextElementSibling;
    while (next && next.classList.contains('ln-msg')) { h += next.offsetHeight; next = next.nextElementSibling; }
    if (top < box.scrollTop + 2 || top + h > box.scrollTop + box.clientHeight - 2) box.scrollTop = Math.max(0, top - (box.clientHeight - h) / 2);
  }

  // The page's own state, for tests and links.
  function r4(v) { var x = Math.round(v * 1e4) / 1e4; return x === 0 ? 0 : x; }
  var lastState = '';
  // sample, line, links_deg, tip_mm, objects_mm and error are the sample's
  // (the last done by t); t, counts and tip are the executed path's at t.
  function writeState() {
    var s = S[cur];
    var tip = fk(s.links_deg || []).tip;
    var e = s.flags && s.flags.error;
    var counts = null, at = null;
    if (EX) {
      var c = EX.countsAt(nowT);
      counts = {};
      EX.letters.forEach(function (L) { counts[L] = r4(c[L]); });
      var m = fk(EX.linksOf(c)).tip;
      at = [r4(m[3]), r4(m[7]), r4(m[11])];
    }
    var json = JSON.stringify({
      sample: cur,
      line: s.line == null ? null : s.line,
      links_deg: s.links_deg || [],
      tip_mm: [r4(tip[3]), r4(tip[7]), r4(tip[11])],
      objects_mm: OBJECTS.map(function (o) { var m = objectPose(o, cur, tip); return m ? [r4(m[3]), r4(m[7]), r4(m[11])] : null; }),
      error: e ? { code: e.code == null ? null : e.code, message: e.message == null ? null : e.message } : null,
      t: Math.round(nowT * 1e6) / 1e6,
      counts: counts,
      tip: at
    });
    if (json !== lastState) { stateEl.textContent = json; lastState = json; }
  }

  // ---------------------------------------------------------------- navigation
  var renderQueued = false;
  function requestRender() {
    if (renderQueued) return;
    renderQueued = true;
    requestAnimationFrame(function () { renderQueued = false; renderAll(); });
  }
  function renderAll() {
    sizeCanvas(view);
    renderView();
    renderPlot();
    renderTrack();
  }

  var hashTimer = 0;
  function go(k, fromPlay) {
    k = clamp(Math.round(num(k, 0)), 0, NS - 1);
    if (!fromPlay && playing) setPlaying(false);
    var changed = k !== cur;
    cur = k;
    nowT = tOf(cur);
    if (!fromPlay) playT = nowT;
    if (changed || !fromPlay) { updatePanel(); writeState(); }
    requestRender();
    if (!fromPlay) scheduleHash();
  }
  // To time t of the executed path: the arm where the motors have it then.
  function goT(t, fromPlay) {
    t = clamp(num(t, 0), 0, T_END);
    if (!fromPlay && playing) setPlaying(false);
    nowT = t;
    cur = sampleAt(t);
    if (!fromPlay) playT = t;
    updatePanel();
    writeState();
    requestRender();
    if (!fromPlay) scheduleHash();
  }
  function scheduleHash() {
    clearTimeout(hashTimer);
    hashTimer = setTimeout(function () {
      var rest = (location.hash || '').replace(/^#/, '').split('&').filter(function (p) { return p && !/^(sample|t)=/.test(p); });
      var here = atSample() ? 'sample=' + cur : 't=' + Math.round(nowT * 1e6) / 1e6;
      var h = '#' + [here].concat(rest).join('&');
      if (location.hash === h) return;
      try { history.replaceState(null, '', h); } catch (e) { try { location.replace(h); } catch (e2) { /* no link then */ } }
    }, 300);
  }
  // Between two samples, back is to the last one done.
  function stepSample(d) { go(d < 0 && !atSample() ? cur : cur + d); }
  // Statement steps: forward to the end of this statement (or the next one's),
  // back to the end of the previous one (the start of this one).
  function stepSeg(d) {
    var k = S[cur].segment;
    if (d > 0) {
      if (k == null) { if (SEG.length) go(segLast(0)); else go(NS - 1); return; }
      var end = segLast(k);
      if (cur < end) { go(end); return; }
      for (var n = k + 1; n < SEG.length; n++) if (segLast(n) > cur) { go(segLast(n)); return; }
      go(NS - 1);
    } else {
      if (k == null) { go(0); return; }
      go(Math.max(0, segFirst(k) - 1));
    }
  }

  function sampleAt(t) {
    var lo = 0, hi = NS - 1;
    if (t <= tOf(0)) return 0;
    if (t >= tOf(hi)) return hi;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (tOf(mid) <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  function setPlaying(on) {
    if (on === playing) return;
    playing = on;
    $('icon-play').hidden = on;
    $('icon-pause').hidden = !on;
    if (on) {
      if (cur >= NS - 1) { cur = 0; nowT = 0; updatePanel(); }
      playT = nowT;
      lastNow = performance.now();
      requestAnimationFrame(tick);
    } else {
      // paused where it is, between samples too
      nowT = playT;
      cur = sampleAt(nowT);
      updatePanel(); writeState(); scheduleHash();
      requestRender();
    }
  }
  function tick(now) {
    if (!playing) return;
    var dt = Math.min(0.25, Math.max(0, (now - lastNow) / 1000));
    lastNow = now;
    playT += dt * speed;
    if (playT >= T_END) {
      playT = T_END;
      go(NS - 1, true);
      setPlaying(false);
      return;
    }
    goT(playT, true);
    requestAnimationFrame(tick);
  }

  // ---------------------------------------------------------------- input
  function bindUI() {
    $('play').addEventListener('click', function () { setPlaying(!playing); });
    $('prev-sample').addEventListener('click', function () { stepSample(-1); });
    $('next-sample').addEventListener('click', function () { stepSample(1); });
    $('prev-seg').addEventListener('click', function () { stepSeg(-1); });
    $('next-seg').addEventListener('click', function () { stepSeg(1); });
    var sp = $('speed');
    sp.addEventListener('change', function () { speed = +sp.value || 1; sp.blur(); });
    function bumpSpeed(d) {
      var i = clamp(sp.selectedIndex + d, 0, sp.options.length - 1);
      sp.selectedIndex = i; speed = +sp.value || 1;
    }

    Array.prototype.forEach.call(doc.querySelectorAll('[data-view]'), function (b) {
      b.addEventListener('click', function () { setMode(b.getAttribute('data-view')); });
    });
    $('reset-view').addEventListener('click', function () { resetView(); });
    ['path', 'ghosts', 'frames'].forEach(function (k) {
      var c = $('show-' + k);
      c.addEventListener('change', function () { show[k] = c.checked; requestRender(); });
    });

    doc.addEventListener('keydown', function (e) {
      var tag = e.target && e.target.tagName;
      if (e.ctrlKey || e.metaKey || e.altKey) return;
      if (tag === 'INPUT' && e.target.type !== 'checkbox') return;
      var k = e.key;
      if (k === ' ' || k === 'Spacebar') { e.preventDefault(); setPlaying(!playing); }
      else if (k === 'ArrowRight') { e.preventDefault(); if (e.shiftKey) stepSeg(1); else stepSample(1); }
      else if (k === 'ArrowLeft') { e.preventDefault(); if (e.shiftKey) stepSeg(-1); else stepSample(-1); }
      else if (k === 'Home') { e.preventDefault(); go(0); }
      else if (k === 'End') { e.preventDefault(); go(NS - 1); }
      else if (k === '[') stepSeg(-1);
      else if (k === ']') stepSeg(1);
      else if (k === '-') bumpSpeed(-1);
      else if (k === '+' || k === '=') bumpSpeed(1);
      else if (k === 'r' || k === 'R') { resetView(); }
      else if (k === '1') setMode('persp');
      else if (k === '2') setMode('top');
      else if (k === '3') setMode('front');
      else if (k === '4') setMode('side');
      else if (k === 'e' || k === 'E') nextError();
    });
    // a focused button must not also take the space bar as a click
    doc.addEventListener('keyup', function (e) { if (e.key === ' ' && e.target && (e.target.tagName === 'BUTTON' || e.target.tagName === 'SELECT')) e.preventDefault(); });

    // the view: orbit, pan, zoom
    var drag = null;
    view.addEventListener('pointerdown', function (e) {
      drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button !== 0 || cam.mode !== 'persp' };
      try { view.setPointerCapture(e.pointerId); } catch (err) { /* a synthetic event has no pointer */ }
      view.classList.add('dragging');
    });
    view.addEventListener('pointermove', function (e) {
      if (!drag) return;
      var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        var b = basisOf(cam.mode);
        var k = cam.mode === 'persp' ? (view.ch / 2) / Math.tan(FOV / 2) / cam.dist : cam.scale;
        cam.target = add(add(cam.target, b.r, -dx / k), b.u, dy / k);
      } else {
        cam.az -= dx * 0.008;
        cam.el = clamp(cam.el + dy * 0.008, -0.2, 89 * D2R);
      }
      requestRender();
    });
    function endDrag() { drag = null; view.classList.remove('dragging'); }
    view.addEventListener('pointerup', endDrag);
    view.addEventListener('pointercancel', endDrag);
    view.addEventListener('contextmenu', function (e) { e.preventDefault(); });
    view.addEventListener('dblclick', function () { resetView(); });
    view.addEventListener('wheel', function (e) {
      e.preventDefault();
      var f = Math.exp(clamp(e.deltaY, -300, 300) * (e.deltaMode === 1 ? 0.05 : 0.0015));
      if (cam.mode === 'persp') cam.dist = clamp(cam.dist * f, 150, 50000);
      else {
        var r = view.getBoundingClientRect();
        var mx = e.clientX - r.left - view.cw / 2, my = e.clientY - r.top - view.ch / 2;
        var s0 = cam.scale, s1 = clamp(s0 / f, 0.02, 50);
        var b = BASES[cam.mode];
        cam.target = add(add(cam.target, b.r, mx / s0 - mx / s1), b.u, -(my / s0 - my / s1));
        cam.scale = s1;
      }
      requestRender();
    }, { passive: false });

    // seeking on the timeline and on the plot
    function seeker(canvas, toT) {
      var on = false;
      function at(e) {
        var r = canvas.getBoundingClientRect();
        goT(toT(e.clientX - r.left));
      }
      canvas.addEventListener('pointerdown', function (e) { on = true; try { canvas.setPointerCapture(e.pointerId); } catch (err) { /* as above */ } at(e); });
      canvas.addEventListener('pointermove', function (e) { if (on) at(e); });
      canvas.addEventListener('pointerup', function () { on = false; });
      canvas.addEventListener('pointercancel', function () { on = false; });
    }
    seeker(track, function (x) { return clamp((x - TR.pad) / Math.max(1, track.cw - 2 * TR.pad), 0, 1) * T_END; });
    seeker(plot, function (x) { return clamp((x - PL.left) / Math.max(1, plot.cw - PL.left - PL.right), 0, 1) * T_END; });

    window.addEventListener('hashchange', function () {
      var v = /(?:^#|[#&;])view=(persp|top|front|side)\b/.exec(location.hash || '');
      if (v && v[1] !== cam.mode) setMode(v[1]);
      var t = hashTime();
      if (t != null) { if (Math.abs(t - nowT) > 1e-9) goT(t); return; }
      var k = hashSample();
      if (k != null && (k !== cur || !atSample())) go(k);
    });
    if (window.ResizeObserver) {
      // only a real change of size redraws (the first report is the size already drawn)
      var sizes = {};
      var ro = new ResizeObserver(function (entries) {
        var changed = false;
        entries.forEach(function (en) {
          var r = en.contentRect, key = Math.round(r.width) + 'x' + Math.round(r.height);
          if (sizes[en.target.id] !== key) { if (sizes[en.target.id] != null) changed = true; sizes[en.target.id] = key; }
        });
        if (changed) requestRender();
      });
      ['view-wrap', 'plot-wrap', 'timeline'].forEach(function (id) {
        var e = $(id), r = e.getBoundingClientRect();
        sizes[id] = Math.round(r.width) + 'x' + Math.round(r.height);
        ro.observe(e);
      });
    } else window.addEventListener('resize', requestRender);
  }

  function nextError() {
    if (!errRanges.length) return;
    for (var i = 0; i < errRanges.length; i++) if (errRanges[i][0] > cur) { go(errRanges[i][0]); return; }
    go(errRanges[0][0]);
  }

  function setMode(m) {
    if (!m || (m !== 'persp' && !BASES[m])) return;
    cam.mode = m;
    Array.prototype.forEach.call(doc.querySelectorAll('[data-view]'), function (b) { b.classList.toggle('on', b.getAttribute('data-view') === m); });
    $('view-hint').textContent = m === 'persp' ? 'drag: orbit \u00b7 shift-drag: pan \u00b7 wheel: zoom \u00b7 double-click: reset' : 'drag: pan \u00b7 wheel: zoom \u00b7 double-click: reset';
    fitView();
    requestRender();
  }

  // #t=SECONDS: a time of the executed path (clamped to the program's).
  function hashTime() {
    var m = /(?:^#|[#&;])t=([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)/.exec(location.hash || '');
    if (!m) return null;
    var t = parseFloat(m[1]);
    return isFinite(t) ? clamp(t, 0, T_END) : null;
  }
  function hashSample() {
    var m = /(?:^#|[#&;])sample=(-?\d+)/.exec(location.hash || '');
    if (!m) return null;
    var k = parseInt(m[1], 10);
    return clamp(isFinite(k) ? k : 0, 0, NS - 1);
  }

  // ---------------------------------------------------------------- start
  buildPanel();
  bindUI();
  sizeCanvas(view);
  fitView();
  var v0 = /(?:^#|[#&;])view=(persp|top|front|side)\b/.exec(location.hash || '');
  if (v0) setMode(v0[1]);
  var t0 = hashTime(), k0 = hashSample();
  cur = t0 != null ? sampleAt(t0) : k0 == null ? 0 : k0;
  nowT = t0 != null ? t0 : tOf(cur);
  playT = nowT;
  updatePanel();
  renderAll();
  writeState();
  // For tests and for other pages that embed this one.
  window.rhinoViewer = {
    go: function (k) { go(k); return cur; },
    seek: function (t) { goT(t); return nowT; },
    time: function () { return nowT; },
    sample: function () { return cur; },
    play: function () { setPlaying(true); },
    pause: function () { setPlaying(false); },
    view: function (m) { setMode(m); },
    camera: function (c) {
      if (c) {
        if (c.az != null) cam.az = c.az * D2R;
        if (c.el != null) cam.el = clamp(c.el * D2R, -0.2, 89 * D2R);
        if (c.dist != null) cam.dist = c.dist;
        if (c.scale != null) cam.scale = c.scale;
        if (c.target) cam.target = c.target.slice(0, 3);
        renderAll();
      }
      return { mode: cam.mode, az: cam.az / D2R, el: cam.el / D2R, dist: cam.dist, scale: cam.scale, target: cam.target.slice() };
    },
    state: function () { return JSON.parse(stateEl.textContent); }
  };
  doc.body.setAttribute('data-ready-ms', String(Math.round(performance.now())));
  doc.body.setAttribute('data-ready', '1');
})();
