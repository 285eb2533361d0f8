  // The page's modules, 4 of 7: what the 3D view draws over the scene:
  // MOVE ends, ghosts, the current and the failed target, the gizmo.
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
    for (var i = 0; i < DIAG.length; i++) if (DIAG[i].code === FAILED.code && DIAG[i].sample != null) { s = DIAG[i].sample - 1 - S0; break; }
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
