/**
 * A small XML parser for VTK XML files, working on bytes (no DOMParser: it runs in Node too).
 * Elements keep the byte range of their leading text (where VTK puts inline data) instead
 * of a decoded string. Parsing stops at <AppendedData>: what follows its `_` is raw binary.
 */
import { ZSweepError } from '../core/errors';
import { latin1, showToken } from './text';

export interface XmlElement {
  name: string;
  attrs: Record<string, string>;
  children: XmlElement[];
  /** Byte offset of the element's '<'. */
  start: number;
  /** Byte range of the text before the first child (or the end tag). */
  textStart: number;
  textEnd: number;
}

export interface XmlDocument {
  root: XmlElement;
  /** Byte offset just after the `_` that opens the appended data, if any. */
  appendedStart?: number;
  appendedEncoding?: string;
}

/** Bytes lineOf has scanned, for the test that reading many pieces never counts lines. */
export const lineOfStats = { scanned: 0 };

/**
 * 1-based line of a byte offset, for messages only: it scans from the file's start, so it
 * is called when an error is thrown, never on the success path (that made many pieces
 * quadratic, issue 17).
 */
export function lineOf(b: Uint8Array, pos: number): number {
  let line = 1;
  const end = Math.min(pos, b.length);
  lineOfStats.scanned += end;
  for (let i = 0; i < end; i++) if (b[i] === 10) line++;
  return line;
}

const ENTITIES: Record<string, string> = { lt: '<', gt: '>', amp: '&', quot: '"', apos: "'" };

function decodeEntities(s: string): string {
  if (s.indexOf('&') < 0) return s;
  return s.replace(/&(#x[0-9a-fA-F]+|#[0-9]+|[a-zA-Z]+);/g, (m, e: string) => {
    if (e[0] === '#') {
      const code = e[1] === 'x' ? parseInt(e.slice(2), 16) : parseInt(e.slice(1), 10);
      return code <= 0x10ffff ? String.fromCodePoint(code) : m; // beyond Unicode: left as written
    }
    return ENTITIES[e] ?? m;
  });
}

/**
 * XML's attribute-value normalization (a tab, CR or LF becomes a space), extended to control
 * characters written as character references: values reach messages, which are one line.
 */
function normalizeValue(s: string): string {
  return /[\x00-\x1f\x7f]/.test(s) ? s.replace(/[\x00-\x1f\x7f]/g, ' ') : s;
}

function isNameByte(c: number): boolean {
  return (c >= 65 && c <= 90) || (c >= 97 && c <= 122) || (c >= 48 && c <= 57) || c === 95 || c === 45 || c === 46 || c === 58;
}

/**
 * Longest element or attribute name, and attribute value, read (VTK's are short): a longer
 * one is a corrupt file, refused before it becomes a string (strings stop near 2^29).
 */
export const MAX_XML_NAME = 1024;
export const MAX_XML_VALUE = 1 << 20;
/**
 * Deepest element nesting read: VTK files nest about 8 deep, .vtm blocks a few more. Deeper
 * is refused, so that readers may recurse over the tree (6,000 nested <Block>s overflowed
 * the stack of the .vtm walk).
 */
export const MAX_XML_DEPTH = 256;

function isWs(c: number): boolean {
  return c === 32 || c === 10 || c === 13 || c === 9;
}

export function parseXml(b: Uint8Array, label = 'VTU'): XmlDocument {
  const n = b.length;
  let p = 0;
  function fail(msg: string, at = p): never {
    throw new ZSweepError('PARSE_ERROR', `${label} line ${lineOf(b, at)}: ${msg}`);
  }
  const indexOf = (s: string, from: number): number => {
    const c0 = s.charCodeAt(0);
    let i = from;
    outer: for (;;) {
      i = b.indexOf(c0, i);
      if (i < 0 || i + s.length > n) return -1;
      for (let j = 1; j < s.length; j++) {
        if (b[i + j] !== s.charCodeAt(j)) {
          i++;
          continue outer;
        }
      }
      return i;
    }
  };
  const startsAt = (s: string, at: number): boolean => {
    if (at + s.length > n) return false;
    for (let j = 0; j < s.length; j++) if (b[at + j] !== s.charCodeAt(j)) return false;
    return true;
  };

  const stack: XmlElement[] = [];
  let root: XmlElement | undefined;
  let appendedStart: number | undefined;
  let appendedEncoding: string | undefined;

  while (p < n) {
    const lt = indexOf('<', p);
    if (lt < 0) {
      p = n;
      break;
    }
    // Text between p and lt belongs to the innermost open element.
    if (stack.length === 0) {
      for (let i = p; i < lt; i++)
        if (!isWs(b[i]) && !(i < 3 && (b[i] === 0xef || b[i] === 0xbb || b[i] === 0xbf)))
          fail(`text outside the root element: ${showToken(latin1(b, i, Math.min(lt, i + 20)))}`, i);
    }
    p = lt;
    if (startsAt('<?', p)) {
      const e = indexOf('?>', p + 2);
      if (e < 0) fail('unterminated <? ... ?>');
      p = e + 2;
      continue;
    }
    if (startsAt('<!--', p)) {
      const e = indexOf('-->', p + 4);
      if (e < 0) fail('unterminated comment');
      p = e + 3;
      continue;
    }
    if (startsAt('<![CDATA[', p)) {
      const e = indexOf(']]>', p + 9);
      if (e < 0) fail('unterminated CDATA section');
      p = e + 3;
      continue;
    }
    if (startsAt('<!', p)) {
      const e = indexOf('>', p + 2);
      if (e < 0) fail('unterminated <! ... >');
      p = e + 1;
      continue;
    }
    if (startsAt('</', p)) {
      let q = p + 2;
      while (q < n && isNameByte(b[q])) q++;
      if (q - p - 2 > MAX_XML_NAME) fail(`an end tag's name is longer than ${MAX_XML_NAME} bytes`);
      const name = latin1(b, p + 2, q);
      while (q < n && isWs(b[q])) q++;
      if (b[q] !== 62) fail(`malformed end tag </${name}`);
      const top = stack.pop();
      if (!top) fail(`</${name}> closes nothing`);
      if (top.name !== name) fail(`</${name}> closes <${top.name}> (opened on line ${lineOf(b, top.start)})`);
      if (top.children.length === 0) top.textEnd = p;
      p = q + 1;
      continue;
    }
    // Start tag.
    const start = p;
    let q = p + 1;
    while (q < n && isNameByte(b[q])) q++;
    if (q - p - 1 > MAX_XML_NAME) fail(`an element name is longer than ${MAX_XML_NAME} bytes`);
    const name = latin1(b, p + 1, q);
    if (name === '') fail(`malformed tag: ${showToken(latin1(b, p, Math.min(n, p + 20)))}`);
    const attrs: Record<string, string> = {};
    let selfClosing = false;
    for (;;) {
      while (q < n && isWs(b[q])) q++;
      if (q >= n) fail(`unterminated tag <${name}`, start);
      if (b[q] === 62) {
        q++;
        break;
      }
      if (b[q] === 47 && b[q + 1] === 62) {
        selfClosing = true;
        q += 2;
        break;
      }
      const a0 = q;
      while (q < n && isNameByte(b[q])) q++;
      if (q === a0) fail(`malformed attribute in <${name}>: ${showToken(latin1(b, q, Math.min(n, q + 20)))}`, q);
      if (q - a0 > MAX_XML_NAME) fail(`an attribute name in <${name}> is longer than ${MAX_XML_NAME} bytes`, a0);
      const aname = latin1(b, a0, q);
      while (q < n && isWs(b[q])) q++;
      if (b[q] !== 61) fail(`attribute ${aname} of <${name}> has no value`, q);
      q++;
      while (q < n && isWs(b[q])) q++;
      const quote = b[q];
      if (quote !== 34 && quote !== 39) fail(`attribute ${aname} of <${name}> is not quoted`, q);
      const v0 = q + 1;
      q = v0;
      while (q < n && b[q] !== quote) q++;
      if (q >= n) fail(`unterminated value of attribute ${aname} in <${name}>`, v0);
      if (q - v0 > MAX_XML_VALUE) fail(`attribute ${aname} of <${name}> is ${q - v0} bytes long, more than ${MAX_XML_VALUE}`, v0);
      for (let i = v0; i < q; i++) {
        if (b[i] < 32 && !isWs(b[i]))
          fail(`attribute ${aname} of <${name}> holds the control byte ${showToken(String.fromCharCode(b[i]))}`, i);
      }
      attrs[aname] = normalizeValue(decodeEntities(latin1(b, v0, q)));
      q++;
    }
    const el: XmlElement = { name, attrs, children: [], start, textStart: q, textEnd: q };
    const parent = stack[stack.length - 1];
    if (parent) {
      if (parent.children.length === 0) parent.textEnd = start;
      parent.children.push(el);
    } else if (root) {
      fail(`a second root element <${name}>`, start);
    } else {
      root = el;
    }
    p = q;
    if (selfClosing) continue;
    if (stack.length >= MAX_XML_DEPTH) fail(`elements nest more than ${MAX_XML_DEPTH} deep (<${name}>)`, start);
    stack.push(el);
    if (name === 'AppendedData') {
      // Everything after the underscore is data, possibly raw binary: stop parsing here.
      const u = indexOf('_', q);
      if (u < 0) fail('<AppendedData> has no "_" marking the start of its data', start);
      for (let i = q; i < u; i++) if (!isWs(b[i])) fail('<AppendedData> must start with "_"', i);
      appendedStart = u + 1;
      appendedEncoding = attrs.encoding ?? 'raw';
      return { root: root!, appendedStart, appendedEncoding };
    }
  }
  if (!root) fail('no XML element found', 0);
  if (stack.length)
    fail(
      `the file ends inside <${stack[stack.length - 1].name}> (opened on line ${lineOf(b, stack[stack.length - 1].start)})`,
      n,
    );
  return { root: root!, appendedStart, appendedEncoding };
}
