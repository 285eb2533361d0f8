  // The page's modules, 7 of 7: moving through the program (samples,
  // statements, time, playback), the input, and the start.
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
    t = clamp(num(t, T_START), T_START, T_END);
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
      var here = atSample() ? 'sample=' + (cur + S0) : 't=' + Math.round(nowT * 1e6) / 1e6;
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
      if (cur >= NS - 1) { cur = 0; nowT = T_START; updatePanel(); }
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
    seeker(track, function (x) { return T_START + clamp((x - TR.pad) / Math.max(1, track.cw - 2 * TR.pad), 0, 1) * (T_END - T_START); });
    seeker(plot, function (x) { return T_START + clamp((x - PL.left) / Math.max(1, plot.cw - PL.left - PL.right), 0, 1) * (T_END - T_START); });

    window.addEventListener('hashchange', function () {
      var v = /(?:^#|[#&;])view=(persp|top|front|side)\b/.exec(location.hash || '');
      if (v && v[1] !== cam.mode) setMode(v[1]);
      var t = hashTime();
      if (t != null) { if (Math.abs(t - nowT) > 1e-9) goT(t); return; }
      var k = hashSample();
      if (k != null && (k !== cur || !atSample())) go(k);
    });
    if (window.ResizeObserver) {
      // only a real change of size redraws (the first report is the size
      // already drawn), at once: the observer runs before the frame is
      // painted, so no frame shows the canvases stretched to the new size
      var sizes = {};
      var ro = new ResizeObserver(function (entries) {
        var changed = false;
        entries.forEach(function (en) {
          var r = en.contentRect, key = Math.round(r.width) + 'x' + Math.round(r.height);
          if (sizes[en.target.id] !== key) { if (sizes[en.target.id] != null) changed = true; sizes[en.target.id] = key; }
        });
        if (changed) renderAll();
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
    return isFinite(t) ? clamp(t, T_START, T_END) : null;
  }
  function hashSample() {
    var m = /(?:^#|[#&;])sample=(-?\d+)/.exec(location.hash || '');
    if (!m) return null;
    var k = parseInt(m[1], 10);
    return clamp(isFinite(k) ? k - S0 : 0, 0, NS - 1);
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
    go: function (k) { go(k - S0); return cur + S0; },
    seek: function (t) { goT(t); return nowT; },
    time: function () { return nowT; },
    sample: function () { return cur + S0; },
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
    state: function () { return JSON.parse(stateEl.textContent); },
    // the trace as the page holds it (a part's references by place)
    trace: function () { return T; }
  };
  doc.body.setAttribute('data-ready-ms', String(Math.round(performance.now())));
  doc.body.setAttribute('data-ready', '1');
