// The live view's status: the link's and the delivery's counters, the nodes' status words, the
// MuJoCo picture and the state line.
'use strict';
function fmt(v, digits) { return v === null || v === undefined ? '–' : Number(v).toFixed(digits); }
let running = true, frameAgeS = null, frameAgeAt = 0, imageId = 0, imageLoading = false, imageUrl = null;

function showStatus(s) {
  const c = s.counters, l = c.link;
  $('source').textContent = s.source || '';
  const set = (id, v, bad) => { const e = $(id); e.textContent = v; e.className = bad ? 'bad' : ''; };
  set('rate', fmt(s.rate_hz, 1));
  set('frames', l.frames);
  set('accepted', c.accepted);
  set('lost', l.lost, l.lost > 0);
  set('crc-errors', l.crc_errors, l.crc_errors > 0);
  set('rejected', c.rejected, c.rejected > 0);
  set('gaps', c.gaps, c.gaps > 0);
  set('longest-gap', fmt(c.longest_gap_us / 1000, 1));
  set('truncated', l.truncated + ' / ' + l.bad_header);
  set('garbage', l.garbage_bytes);
  set('bytes', c.bytes);
  const d = s.delivery;
  if (d) {
    const n = (v) => (v === null || v === undefined ? 'unknown' : v);
    set('delivery', d.received + ' / ' + d.expected, d.missing > 0);
    set('missing-before', (d.before_first_exact ? '' : '≥ ') + d.missing_before_first,
        d.missing_before_first > 0);
    set('missing-inside', d.missing_inside, d.missing_inside > 0);
    set('missing-after', n(d.missing_after_last), d.missing_after_last > 0);
    set('kernel-drops', n(d.kernel_drops), d.kernel_drops > 0);
  }
  showNodes(s.node_status);
  setHeadingAlignment(!!s.align_heading, s.heading_alignment_deg);
  running = s.running;
  frameAgeS = s.frame_age_s === undefined ? null : s.frame_age_s;
  frameAgeAt = performance.now();
  state.status_loaded = true;
  // The server restarted with a new feed: its indices are behind ours.
  if (s.latest_index !== null && state.last_index !== null && s.latest_index < state.last_index) {
    clearHistory();
    connect();
    return;
  }
  if (s.latest_t_s !== null) {
    const ns = s.node_status || {};
    const flags = (k) => (ns[k] && Array.isArray(ns[k].flags) ? ns[k].flags.length : 0);
    healthH.t.push(s.latest_t_s);
    healthH.rate.push(s.rate_hz);
    healthH.linkErrors.push(l.lost + l.crc_errors + c.rejected + c.gaps);
    healthH.upperFlags.push(flags('upper'));
    healthH.foreFlags.push(flags('forearm'));
    if (healthH.t.length > HISTORY_MAX) for (const col of Object.values(healthH)) col.splice(0, HISTORY_MAX / 2);
  }
  if (s.image && s.image.id !== 0 && s.image.id !== imageId && !imageLoading) loadImage();
}

// Per node, its status word, the names of the bits set, its counters and since when each bit
// was seen. Absent: the card stays hidden.
function showNodes(ns) {
  const card = $('nodes-card'), table = $('nodes');
  if (!ns || typeof ns !== 'object' || Object.keys(ns).length === 0) { card.hidden = true; return; }
  card.hidden = false;
  const rows = [];
  const cell = (t, cls) => { const td = document.createElement('td'); td.textContent = t;
                             if (cls) td.className = cls; return td; };
  const row = (a, b, cls) => { const tr = document.createElement('tr'); tr.append(cell(a), cell(b, cls));
                               rows.push(tr); };
  for (const [node, v] of Object.entries(ns)) {
    const tr = document.createElement('tr');
    const td = cell(node, 'node-name'); td.colSpan = 2; tr.append(td); rows.push(tr);
    if (v === null || typeof v !== 'object') { row('status', String(v)); continue; }
    for (const [k, x] of Object.entries(v)) {
      if (typeof x === 'number' && (k === 'status_word' || k === 'flags')) {
        row(k, '0x' + x.toString(16).padStart(6, '0'), x !== 0);
      } else if (Array.isArray(x)) {
        row(k, x.length ? x.join(', ') : 'none', (k === 'flags' || k === 'names') && x.length > 0);
      } else if (x !== null && typeof x === 'object') {
        for (const [ck, cv] of Object.entries(x)) {
          const t = cv !== null && typeof cv === 'object'
            ? Object.entries(cv).map(([a, b]) => a + ' ' + b).join(', ') : String(cv);
          row(k + ' ' + ck, t);
        }
      } else {
        row(k, String(x));
      }
    }
  }
  table.replaceChildren(...rows);
  state.nodes = Object.keys(ns);
}

// The MuJoCo picture, when the twin renders one; fetched as a blob so the id shown is the id of
// the bytes shown (X-Image-Id).
async function loadImage() {
  imageLoading = true;
  try {
    const r = await fetch('/api/arm.png', { cache: 'no-store' });
    if (!r.ok) throw new Error('/api/arm.png: HTTP ' + r.status);
    const id = Number(r.headers.get('X-Image-Id'));
    const url = URL.createObjectURL(await r.blob());
    const img = $('arm-image');
    await new Promise((resolve, reject) => {
      img.onload = resolve;
      img.onerror = () => reject(new Error('/api/arm.png: not a loadable image'));
      img.src = url;
    });
    if (imageUrl) URL.revokeObjectURL(imageUrl);
    imageUrl = url;
    imageId = id;
    state.image_id = id;
    $('image-card').hidden = false;
    $('image-info').textContent = 'frame ' + r.headers.get('X-Sample-Index') + ', ' +
                                  img.naturalWidth + '×' + img.naturalHeight;
  } catch (e) {
    showError(e);
  } finally {
    imageLoading = false;
  }
}

// The state line, on a timer too: "no data for N s" counts on while nothing comes.
let lastNewPointAt = 0;
function showState() {
  const el = $('state');
  const age = frameAgeS === null ? null : frameAgeS + (performance.now() - frameAgeAt) / 1000;
  const stale = age !== null ? age > STALE_S : (performance.now() - lastNewPointAt) / 1000 > STALE_S;
  let text, cls;
  if (state.stream === 'reconnecting') { text = 'server not answering'; cls = 'error'; }
  else if (state.stream === 'ended' || !running) { text = 'source ended'; cls = 'ended'; }
  else if (state.last_index === null && age === null) { text = 'waiting for frames'; cls = 'stale'; }
  else if (stale) { text = age === null ? 'no new frames' : 'no data for ' + Math.floor(age) + ' s'; cls = 'stale'; }
  else { text = 'live'; cls = 'live'; }
  if (state.paused) { text += ', paused'; }
  el.textContent = text;
  el.className = cls;
  state.state_text = text;
  $('points').textContent = state.frames_received + ' / ' + H.t.length;
  state.history_points = H.t.length;
  $('armtwin-state').textContent = JSON.stringify(state);
}
setInterval(showState, 500);
