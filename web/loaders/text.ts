/**
 * A byte-level scanner for the text parts of mesh files: whitespace-separated tokens and
 * numbers read straight from the bytes, tracking the line number for error messages.
 * No split()/regex over the whole file: large ASCII meshes stay fast and allocation-free.
 * Tokens and lines made into strings are limited (MAX_TOKEN_LENGTH, MAX_LINE_LENGTH), so that
 * binary or endless input gives a ZSweepError, not the engine's "Invalid string length".
 */
import { ZSweepError } from '../core/errors';

const POW10 = [
  1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

const SPACE = 32;
const TAB = 9;
const LF = 10;
const CR = 13;
const VT = 11;
const FF = 12;

/** Longest token (or number) the scanner reads: far above any real one. */
export const MAX_TOKEN_LENGTH = 1 << 16;
/** Longest line restOfLine returns (headers, titles, string values); data lines are read by token. */
export const MAX_LINE_LENGTH = 1 << 20;

export function isSpaceByte(c: number): boolean {
  return c === SPACE || c === LF || c === CR || c === TAB || c === VT || c === FF;
}

/** Latin-1 decode of a byte range (file text is ASCII; anything else shows up as-is). */
export function latin1(b: Uint8Array, start: number, end: number): string {
  let s = '';
  for (let i = start; i < end; i += 4096) {
    s += String.fromCharCode.apply(null, b.subarray(i, Math.min(end, i + 4096)) as unknown as number[]);
  }
  return s;
}

/** Shows a token from a file in a message: quoted, at most 40 characters, control bytes escaped. */
export function showToken(s: string): string {
  const cut = s.length > 40 ? s.slice(0, 40) + '...' : s;
  let out = '';
  for (let i = 0; i < cut.length; i++) {
    const c = cut.charCodeAt(i);
    out += c < 32 || c >= 127 ? '\\x' + c.toString(16).padStart(2, '0') : cut[i];
  }
  return `'${out}'`;
}

export class TextScanner {
  readonly b: Uint8Array;
  pos: number;
  /** 1-based line of `pos`. */
  line: number;
  /** Prefix of error messages, e.g. "TOFF" or "VTK". */
  readonly label: string;

  constructor(bytes: Uint8Array, label: string, pos = 0, line = 1) {
    this.b = bytes;
    this.pos = pos;
    this.line = line;
    this.label = label;
  }

  /**
   * Name places by byte offset instead of line: set once binary blocks are skipped (their
   * newline bytes are not counted).
   */
  byOffset = false;

  /** The byte that ends a line: LF, or CR in files with CR-only line ends (old Mac). */
  private eol = LF;

  /**
   * Takes CR as the line end if the first line ends with a CR not followed by LF (CR-only
   * files); LF (with an optional CR before it) otherwise.
   */
  detectLineEnds(): void {
    const b = this.b;
    let p = this.pos;
    const end = Math.min(b.length, p + MAX_LINE_LENGTH);
    while (p < end && b[p] !== LF && b[p] !== CR) p++;
    this.eol = p < b.length && b[p] === CR && b[p + 1] !== LF ? CR : LF;
  }

  /** Where the scanner is, for messages: "line 12" or "byte 3456". */
  where(): string {
    return this.byOffset ? `byte ${this.pos}` : `line ${this.line}`;
  }

  /** Throws PARSE_ERROR (or `code`) naming the current line or byte offset. */
  fail(msg: string, code: 'PARSE_ERROR' | 'INVALID_MESH' | 'UNSUPPORTED_FORMAT' = 'PARSE_ERROR'): never {
    throw new ZSweepError(code, `${this.label} ${this.where()}: ${msg}`);
  }

  get remaining(): number {
    return this.b.length - this.pos;
  }

  atEnd(): boolean {
    return this.pos >= this.b.length;
  }

  /** Whether at most one word (of a length words have) is left: where a cut-short file fails. */
  atLastWord(): boolean {
    const b = this.b;
    let p = this.pos;
    while (p < b.length && isSpaceByte(b[p])) p++;
    const end = Math.min(b.length, p + MAX_TOKEN_LENGTH + 1);
    while (p < end && !isSpaceByte(b[p])) p++;
    return p >= b.length;
  }

  /** Skips all whitespace, newlines included. */
  skipWs(): void {
    const b = this.b;
    const n = b.length;
    let p = this.pos;
    let line = this.line;
    const eol = this.eol;
    while (p < n) {
      const c = b[p];
      if (c === eol) line++;
      else if (c !== SPACE && c !== TAB && c !== CR && c !== VT && c !== FF) break;
      p++;
    }
    this.pos = p;
    this.line = line;
  }

  /** Skips spaces and tabs (and a CR before LF) but not the end of the line. */
  skipBlank(): void {
    const b = this.b;
    const n = b.length;
    const cr = this.eol === LF;
    let p = this.pos;
    while (p < n) {
      const c = b[p];
      if (c !== SPACE && c !== TAB && !(c === CR && cr) && c !== VT && c !== FF) break;
      p++;
    }
    this.pos = p;
  }

  /** After skipBlank: at a newline or the end of the data. */
  atEol(): boolean {
    return this.pos >= this.b.length || this.b[this.pos] === this.eol;
  }

  /** Consumes the rest of the current line including its newline; returns it without CR/LF. */
  restOfLine(): string {
    const b = this.b;
    const n = b.length;
    const start = this.pos;
    const eol = this.eol;
    let p = start;
    // Stops at the limit: an endless line costs no more than a long one.
    const stop = Math.min(n, start + MAX_LINE_LENGTH + 2);
    while (p < stop && b[p] !== eol) p++;
    let end = p;
    if (end > start && b[end - 1] === CR) end--;
    if (end - start > MAX_LINE_LENGTH)
      this.fail(`a line of more than ${MAX_LINE_LENGTH} characters, where a text line was expected`);
    if (p < n) {
      p++;
      this.line++;
    }
    this.pos = p;
    return latin1(b, start, end);
  }

  /** Next whitespace-delimited token ('' at end of data). */
  token(): string {
    this.skipWs();
    const b = this.b;
    const n = b.length;
    const start = this.pos;
    let p = start;
    const stop = Math.min(n, start + MAX_TOKEN_LENGTH + 1);
    while (p < stop && !isSpaceByte(b[p])) p++;
    if (p - start > MAX_TOKEN_LENGTH)
      this.fail(`a word of more than ${MAX_TOKEN_LENGTH} characters, where a keyword or value was expected`);
    this.pos = p;
    return latin1(b, start, p);
  }

  /** The next token without consuming it. */
  peekToken(): string {
    const pos = this.pos;
    const line = this.line;
    const t = this.token();
    this.pos = pos;
    this.line = line;
    return t;
  }

  /** Reads the token at the current position (no whitespace skipping), for messages. */
  private tokenAt(p: number): string {
    const b = this.b;
    let e = p;
    while (e < b.length && !isSpaceByte(b[e]) && e - p < 60) e++;
    return latin1(b, p, e);
  }

  /**
   * Reads one number (decimal, optional sign, fraction and exponent; also nan/inf/infinity,
   * as C++ streams print them). `what` names the expected value for the error message.
   * Exact: the Clinger fast path when the digits and exponent allow it, Number() otherwise.
   */
  number(what: string): number {
    this.skipWs();
    const b = this.b;
    const n = b.length;
    let p = this.pos;
    if (p >= n) this.fail(`unexpected end of file, expected ${what}`);
    const start = p;
    let neg = false;
    let c = b[p];
    if (c === 45) {
      neg = true;
      p++;
    } else if (c === 43) {
      p++;
    }
    let m = 0;
    let nd = 0;
    let e10 = 0;
    let digits = false;
    let slow = false;
    while (p < n && (c = b[p]) >= 48 && c <= 57) {
      digits = true;
      if (nd < 15) {
        if (m !== 0 || c !== 48) {
          m = m * 10 + (c - 48);
          nd++;
        }
      } else {
        slow = true;
      }
      p++;
    }
    if (p < n && b[p] === 46) {
      p++;
      while (p < n && (c = b[p]) >= 48 && c <= 57) {
        digits = true;
        if (nd < 15) {
          if (m !== 0 || c !== 48) {
            m = m * 10 + (c - 48);
            nd++;
          }
          e10--;
        } else {
          slow = true;
        }
        p++;
      }
    }
    if (!digits) {
      // nan, inf, infinity (any case, optional sign)
      // At most 9 letters ("infinity" and one more): a long run of letters is not read whole.
      let e = p;
      const stop = Math.min(n, p + 9);
      while (e < stop && (b[e] | 32) >= 97 && (b[e] | 32) <= 122) e++;
      const word = latin1(b, p, e).toLowerCase();
      if ((e >= n || isSpaceByte(b[e])) && (word === 'nan' || word === 'inf' || word === 'infinity')) {
        this.pos = e;
        return word === 'nan' ? NaN : neg ? -Infinity : Infinity;
      }
      this.fail(`expected ${what}, found ${showToken(this.tokenAt(start))}`);
    }
    if (p < n && (b[p] | 32) === 101) {
      p++;
      let eneg = false;
      if (p < n && (b[p] === 45 || b[p] === 43)) {
        eneg = b[p] === 45;
        p++;
      }
      let ev = 0;
      let edigits = false;
      while (p < n && (c = b[p]) >= 48 && c <= 57) {
        edigits = true;
        if (ev < 100000) ev = ev * 10 + (c - 48);
        p++;
      }
      if (!edigits) this.fail(`expected ${what}, found ${showToken(this.tokenAt(start))}`);
      e10 += eneg ? -ev : ev;
    }
    if (p < n && !isSpaceByte(b[p])) {
      this.fail(`expected ${what}, found ${showToken(this.tokenAt(start))}`);
    }
    if (p - start > MAX_TOKEN_LENGTH) this.fail(`${what} has more than ${MAX_TOKEN_LENGTH} characters (${p - start})`);
    this.pos = p;
    let v: number;
    if (!slow && m === 0) {
      v = 0;
    } else if (!slow && e10 >= 0 && e10 <= 22) {
      v = m * POW10[e10];
    } else if (!slow && e10 < 0 && e10 >= -22) {
      v = m / POW10[-e10];
    } else {
      v = Number(latin1(b, start, p));
      return v;
    }
    return neg ? -v : v;
  }

  /**
   * Reads a non-negative integer that fits in uint32 (a count). Anything else is a
   * PARSE_ERROR; point ids are read with number() so that bad ids give INVALID_MESH.
   */
  count(what: string): number {
    const v = this.number(what);
    if (!Number.isInteger(v) || v < 0) {
      this.fail(`expected ${what} (a non-negative integer), found ${v}`);
    }
    if (v > 0xffffffff) this.fail(`${what} ${v} is larger than zsweep supports (2^32 - 1)`);
    return v;
  }
}
