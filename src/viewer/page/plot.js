  // The page's modules, 5 of 7: the plot of the link angles over time,
  // and the timeline.
  // ---------------------------------------------------------------- the plot
  var PL = { left: 104, right: 14, top: 8, bottom: 20 };
  function plotX(t, W) { return PL.left + (T_END > T_START ? (t - T_START) / (T_END - T_START) : 0) * (W - PL.left - PL.right); }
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
    var ticks = timeTicks(T_START, T_END, (x1 - x0) / 80);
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
  // Round times from start to end, at most about maxTicks of them.
  function timeTicks(start, end, maxTicks) {
    if (!(end > start)) return [start];
    var steps = [0.1, 0.2, 0.5, 1, 2, 5, 10, 15, 30, 60, 120, 300, 600, 900, 1800, 3600, 7200, 14400, 28800, 86400];
    var st = steps[steps.length - 1];
    for (var i = 0; i < steps.length; i++) if ((end - start) / steps[i] <= Math.max(1, maxTicks)) { st = steps[i]; break; }
    var out = [];
    for (var t = start > 0 ? Math.ceil(start / st - 1e-9) * st : 0; t <= end + 1e-9; t += st) out.push(Math.round(t * 1000) / 1000);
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
  function trackX(t) { var W = track.cw; return TR.pad + (T_END > T_START ? (t - T_START) / (T_END - T_START) : 0) * (W - 2 * TR.pad); }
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
