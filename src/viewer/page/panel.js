  // The page's modules, 6 of 7: the panel (links, motors, gripper,
  // diagnostics, the listing) and #state.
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
    $('sample-end').textContent = String(NS - 1 + S0);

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
    if (d.sample != null) s = d.sample - S0;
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
    $('src-info').textContent = SEG.length + (SEG.length === 1 ? ' statement run' : ' statements run') + (T.cycle_start != null ? ', cycling from ' + T.cycle_start : '') +
      (PART ? ', samples ' + S0 + '\u2013' + (S0 + NS - 1) + ' of ' + num(PART.samples, NS) + ' (a part)' : '');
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
    $('sample-now').textContent = String(cur + S0);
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
      info.appendChild(el('div', null, 'statement ' + (k + G0 + 1) + ' of ' + (PART ? num(PART.segments, SEG.length) : SEG.length) + '  \u00b7  sample ' + within + ' of ' + num(g2.samples, 0) + ' in it'));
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
      sample: cur + S0,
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
