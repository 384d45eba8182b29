// Loading contour stacks: from a URL, from text, from a dropped or chosen file.  Reading, parsing
// and validation happen in the WASM core of the file worker (file_worker.js, issue 19: never on the
// page's thread); this module tells text from URLs, finds the default stacks, and turns the core's
// flat arrays into a StackModel the views can use.

const kPalette = ['#f0a35e', '#8fc7ff', '#9be07b', '#e38ad6', '#f5e26b', '#7fe0d8'];
const kNamedColors = { pial: '#f0a35e', white: '#8fc7ff' };

// Default stacks written by `brainforest build` into out/ (served at /out/).
export const kDefaultSources = ['/out/contours/pial.json', '/out/contours/white.json'];

// True when the argument is the text of a file rather than a URL: URLs are short and hold no
// whitespace or braces (so a bad text is reported as bad text, not as a missing URL).
export function looksLikeText(s) {
  return s.length > 4096 || /[\s{}[\]]/.test(s.trim()) || /^\s*[{[]/.test(s) || s.trim() === '';
}

export function nameFromUrl(url) {
  const file = String(url).split(/[?#]/)[0].split('/').pop() || 'contours';
  return decodeURIComponent(file).replace(/\.json$/i, '');
}

// Which default stacks exist on the server; missing ones are simply absent.
export async function findDefaultSources() {
  const found = [];
  for (const url of kDefaultSources) {
    try {
      const r = await fetch(url, { method: 'HEAD', cache: 'no-cache' });
      if (r.ok) found.push(url);
    } catch {
      // server unreachable: nothing to load by default
    }
  }
  return found;
}

// A parsed contour stack, ready for the scene and the section view.
export class StackModel {
  constructor(parsed, { name, colorIndex = 0 }) {
    this.name = parsed.name || name || 'contours';
    this.label = name && name !== this.name ? `${this.name} (${name})` : this.name;
    this.summary = parsed.summary;
    this.offsets = parsed.sections;
    const f = parsed.frame;
    this.frame = {
      origin: [f[0], f[1], f[2]],
      u: [f[3], f[4], f[5]],
      v: [f[6], f[7], f[8]],
      normal: [f[9], f[10], f[11]],
    };
    this.geometry = parsed.geometry;
    this.color = kNamedColors[this.name.toLowerCase()] ?? kPalette[colorIndex % kPalette.length];
  }
  get sectionCount() {
    return this.offsets.length;
  }
  get contourCount() {
    return this.geometry.contourSection.length;
  }
  get pointCount() {
    return this.geometry.points.length / 3;
  }
  // Contour index range [begin, end) of section k.
  contoursOf(k) {
    const s = this.geometry.sectionStart;
    return [s[k], s[k + 1]];
  }
  // Index of the section whose offset is within `tolerance` of `offset`, or -1.
  sectionNear(offset, tolerance) {
    const o = this.offsets;
    let lo = 0;
    let hi = o.length - 1;
    if (hi < 0) return -1;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (o[mid] < offset) lo = mid + 1;
      else hi = mid;
    }
    let best = lo;
    if (lo > 0 && Math.abs(o[lo - 1] - offset) < Math.abs(o[lo] - offset)) best = lo - 1;
    return Math.abs(o[best] - offset) <= tolerance ? best : -1;
  }
  // Half the median section spacing: sections of two stacks closer than this are the same cut.
  matchTolerance() {
    const o = this.offsets;
    if (o.length < 2) return 1e-6;
    const gaps = [];
    for (let i = 1; i < o.length; ++i) gaps.push(o[i] - o[i - 1]);
    gaps.sort((a, b) => a - b);
    return 0.5 * gaps[gaps.length >> 1];
  }
}
