  // The page's modules, 2 of 7: the state shown, the canvases, the
  // projection and the camera's fit, and the drawing of the arm.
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
