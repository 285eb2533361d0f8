  // rhino graphic simulator. The page's modules (src/viewer/page/) are
  // inlined in order as the body of one function, rhinoPage(T), of the
  // trace T that decode.js read. 1 of 7: helpers, the trace's fields, the kinematics,
  // and the tables made once from the samples (the executed path, the
  // ghosts, the scene's extent).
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
  // T is the trace, as decode.js read it.
  var stateEl = $('state');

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
  // A part of a longer program (`rhino sim --from/--to`): what the page
  // shows and reports keeps the program's sample and statement numbers
  // (S0 and G0 are its first ones'); inside, a sample or a segment is
  // named by its place in the part, and time runs from the part's start.
  var PART = T.part && typeof T.part === 'object' ? T.part : null;
  var S0 = PART ? num(PART.first_sample, 0) : 0;
  var G0 = PART ? num(PART.first_segment, 0) : 0;
  if (PART) {
    S.forEach(function (s) { if (s.segment != null) s.segment -= G0; });
    SEG.forEach(function (g) { g.first_sample = num(g.first_sample, 0) - S0; });
    if (FAILED) FAILED.segment -= G0;
    OBJECTS.forEach(function (o) { (Array.isArray(o.path) ? o.path : []).forEach(function (p) { p.from_sample = num(p.from_sample, 0) - S0; }); });
  }

  function num(v, d) { return typeof v === 'number' && isFinite(v) ? v : d; }
  function tOf(i) { return num(S[i].t, i); }
  var T_END = tOf(NS - 1);
  var T_START = PART ? tOf(0) : 0;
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
  // The tip's position by fk, into out[o..o+2]: the same products in the
  // same order, for rows 0 to 2 only (row 3 stays 0 0 0 1), on arrays made
  // once (the path has many points).
  var FK_A = new Float64Array(12), FK_B = new Float64Array(12), FK_D = new Float64Array(16);
  var FK_J = J.map(function (j) {
    var al = num(j.alpha_deg, 0) * D2R;
    return { off: num(j.offset_deg, 0), d: num(j.d_mm, 0), a: num(j.a_mm, 0), ca: Math.cos(al), sa: Math.sin(al) };
  });
  function fkTipInto(links, out, o) {
    var a = FK_A, b = FK_B, D = FK_D;
    for (var k = 0; k < 12; k++) a[k] = k % 5 === 0 ? 1 : 0;
    for (var i = 0; i < NJ; i++) {
      var j = FK_J[i];
      var th = (num(links[i], 0) + j.off) * D2R;
      var d = j.d, la = j.a, ca = j.ca, sa = j.sa;
      var ct = Math.cos(th), st = Math.sin(th);
      D[0] = ct; D[1] = -st * ca; D[2] = st * sa; D[3] = la * ct;
      D[4] = st; D[5] = ct * ca; D[6] = -ct * sa; D[7] = la * st;
      D[8] = 0; D[9] = sa; D[10] = ca; D[11] = d;
      D[12] = 0; D[13] = 0; D[14] = 0; D[15] = 1;
      for (var r = 0; r < 3; r++) {
        var a0 = a[r * 4], a1 = a[r * 4 + 1], a2 = a[r * 4 + 2], a3 = a[r * 4 + 3];
        for (var c = 0; c < 4; c++) b[r * 4 + c] = a0 * D[c] + a1 * D[4 + c] + a2 * D[8 + c] + a3 * D[12 + c];
      }
      var t = a; a = b; b = t;
    }
    for (r = 0; r < 3; r++) out[o + r] = a[r * 4] * TOOL[3] + a[r * 4 + 1] * TOOL[7] + a[r * 4 + 2] * TOOL[11] + a[r * 4 + 3] * TOOL[15];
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
      else { fkTipInto(s.links_deg || [], pathXYZ, i * 3); x = pathXYZ[i * 3]; y = pathXYZ[i * 3 + 1]; z = pathXYZ[i * 3 + 2]; }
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
    var p = EX ? EX.path(fkTipInto) : null;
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
