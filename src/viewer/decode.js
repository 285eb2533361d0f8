// rhino graphic simulator: reads the trace the page carries and starts the
// page with it. The trace is compressed (README.md here, "The embedded
// trace"): base64 of zlib's deflate of a JSON header and columns of
// integers, each the difference from the one before; the browser inflates
// it itself (DecompressionStream). A trace as `rhino trace` writes it, in
// a <script id="trace" type="application/json">, is read as it is.
// Plain script, the page's last: rhinoPage (the page's modules) and
// rhinoExecuted (executed.js) are defined by then.
(function () {
  'use strict';

  var doc = document;
  var ENCODING = 'rhino-page 1';
  var LETTERS = 'ABCDEFGHIJKLMNOPQRSTUVWXYZ';

  function fatal(msg) {
    var f = doc.getElementById('fatal');
    f.textContent = '';
    var b = doc.createElement('b');
    b.textContent = 'This simulation cannot be shown. ';
    f.appendChild(b);
    f.appendChild(doc.createTextNode(msg));
    f.hidden = false;
    doc.getElementById('app').classList.add('dead');
    doc.getElementById('state').textContent = JSON.stringify({ sample: null, line: null, links_deg: [], tip_mm: null, error: { code: 'TRACE', message: msg } });
    doc.body.setAttribute('data-ready', '1');
  }

  function bytesOf(text) {
    var s = atob(text);
    var n = s.length, u = new Uint8Array(n);
    for (var i = 0; i < n; i++) u[i] = s.charCodeAt(i);
    return u;
  }

  function inflate(bytes) {
    if (typeof DecompressionStream !== 'function') {
      return Promise.reject(new Error('this browser cannot inflate the trace (it has no DecompressionStream): open the page in a current browser'));
    }
    var stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    return new Response(stream).arrayBuffer();
  }

  // LEB128 integers from u, from at on; signed ones zigzagged. Exact up to 2^53.
  function reader(u, at) {
    var n = u.length;
    function uint() {
      var b = u[at++], v = b & 127, mul = 128;
      while (b >= 128) {
        if (at >= n) throw new Error('the trace ends early: the page is damaged');
        b = u[at++];
        v += (b & 127) * mul;
        mul *= 128;
      }
      return v;
    }
    function int() { var v = uint(); return v % 2 ? -(v + 1) / 2 : v / 2; }
    // n values, each the sum of its difference and the one before
    function deltas(count, out, stride, offset) {
      var acc = 0;
      for (var i = 0; i < count; i++) { acc += int(); out[i * stride + offset] = acc; }
      return out;
    }
    function uints(count, out) { for (var i = 0; i < count; i++) out[i] = uint(); return out; }
    function ints(count, out) { for (var i = 0; i < count; i++) out[i] = int(); return out; }
    return { uint: uint, int: int, deltas: deltas, uints: uints, ints: ints, done: function () { return at === n; } };
  }

  // The trace from the payload: the header, a zero byte, the columns.
  function build(buf) {
    var u = new Uint8Array(buf);
    var z = u.indexOf(0);
    if (z < 0) throw new Error('the trace has no header: the page is damaged');
    var T = JSON.parse(new TextDecoder().decode(u.subarray(0, z)));
    var L = T.layout;
    delete T.layout;
    if (!L || L.encoding !== ENCODING) throw new Error('the trace is laid out as "' + (L && L.encoding) + '", not "' + ENCODING + '": write the page again with this rhino');
    var r = reader(u, z + 1);
    var N = L.samples, G = L.segments, R = L.runs, NJ = L.joints, LET = L.letters, M = LET.length;
    var t = r.deltas(N, new Float64Array(N), 1, 0);
    var nRuns = r.uints(N, new Uint32Array(N));
    var seg = r.deltas(N, new Float64Array(N), 1, 0);
    var line = r.deltas(N, new Float64Array(N), 1, 0);
    var grip = r.deltas(N, new Float64Array(N), 1, 0);
    var flag = r.uints(N, new Uint32Array(N));
    var links = new Float64Array(N * NJ);
    for (var j = 0; j < NJ; j++) r.deltas(N, links, NJ, j);
    var counts = new Float64Array(N * M);
    for (var m = 0; m < M; m++) r.deltas(N, counts, M, m);
    var motor = r.uints(R, new Uint8Array(R));
    var step = r.ints(R, new Int32Array(R));
    var start = r.ints(R, new Float64Array(R));
    var len = r.ints(R, new Float64Array(R));
    var stmt = r.uints(G, new Uint32Array(G));
    var index = r.ints(G, new Float64Array(G));
    var first = r.ints(G, new Float64Array(G));
    if (!r.done()) throw new Error('the trace does not end where its layout says: the page is damaged');

    var samples = new Array(N), ri = 0;
    for (var i = 0; i < N; i++) {
      var ti = t[i], runs = new Array(nRuns[i]);
      for (var k = 0; k < runs.length; k++, ri++) {
        var s0 = ti + start[ri];
        runs[k] = { motor: LETTERS.charAt(motor[ri]), step: step[ri], start: s0 / 1e6, end: (s0 + len[ri]) / 1e6 };
      }
      var q = new Array(NJ);
      for (j = 0; j < NJ; j++) q[j] = links[i * NJ + j] / 1e6;
      var c = {};
      for (m = 0; m < M; m++) c[LET[m]] = counts[i * M + m];
      var s = { t: ti / 1e6, runs: runs, segment: seg[i] ? seg[i] - 1 : null, line: line[i] ? line[i] - 1 : null, links_deg: q, counts: c, gripper: grip[i] };
      if (flag[i]) s.flags = L.flags[flag[i] - 1];
      samples[i] = s;
    }
    var segments = new Array(G);
    var part = T.part || null, g0 = part ? part.first_segment : 0, next = part ? part.first_sample : 0;
    for (k = 0; k < G; k++) {
      var st = L.statements[stmt[k]];
      var f = next + first[k];
      segments[k] = { index: g0 + k + index[k], line: st.line, text: st.text, kind: st.kind, first_sample: f, samples: st.samples, target: st.target, error: st.error };
      next = f + st.samples;
    }
    T.samples = samples;
    T.segments = segments;
    return T;
  }

  function read(el) {
    if (!el) return Promise.reject(new Error('the page has no trace'));
    var text = el.textContent;
    // the text is no longer needed: free it (it can be megabytes)
    el.textContent = '';
    if (el.type === 'application/json') return Promise.resolve(JSON.parse(text));
    return inflate(bytesOf(text)).then(build);
  }

  function start(T) {
    if (!T || typeof T !== 'object') throw new Error('the trace is not a JSON object');
    if (!Array.isArray(T.samples) || T.samples.length === 0) throw new Error('the trace has no samples');
    if (!T.robot || !Array.isArray(T.robot.joints) || T.robot.joints.length === 0) throw new Error('the trace has no robot joints');
    return T;
  }

  var failed = function (e) { fatal(e && e.message ? e.message : String(e)); };
  var trace;
  try { trace = read(doc.getElementById('trace')); } catch (e) { trace = Promise.reject(e); }
  trace.then(start).then(function (T) { rhinoPage(T); }, failed);
})();
