  // The page's modules, 3 of 7: the 3D view, painted far to near; the
  // table, the cell's objects, the frames and the path.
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
