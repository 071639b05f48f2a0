/** Typed reads of binary blocks in either byte order, shared by the VTK and VTU readers. */
import type { NumArray } from './mesh';

export type DType = 'int8' | 'uint8' | 'int16' | 'uint16' | 'int32' | 'uint32' | 'int64' | 'uint64' | 'float32' | 'float64';

export const DTYPE_SIZE: Readonly<Record<DType, number>> = {
  int8: 1,
  uint8: 1,
  int16: 2,
  uint16: 2,
  int32: 4,
  uint32: 4,
  int64: 8,
  uint64: 8,
  float32: 4,
  float64: 8,
};

const HOST_LITTLE = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

type Ctor = new (buffer: ArrayBuffer) => NumArray;
const NATIVE: Partial<Record<DType, Ctor>> = {
  int8: Int8Array,
  uint8: Uint8Array,
  int16: Int16Array,
  uint16: Uint16Array,
  int32: Int32Array,
  uint32: Uint32Array,
  float32: Float32Array,
  float64: Float64Array,
};

/** Reads one 64-bit integer as a number (exact below 2^53). */
function get64(dv: DataView, o: number, little: boolean, signed: boolean): number {
  const lo = dv.getUint32(little ? o : o + 4, little);
  const hi = little ? dv.getInt32(o + 4, true) : dv.getInt32(o, false);
  if (signed) return hi * 4294967296 + lo;
  return (hi >>> 0) * 4294967296 + lo;
}

/**
 * Decodes `count` values of `type` at bytes[off..] into a new typed array of the natural
 * kind (64-bit integers become Float64Array). The caller has checked the bytes are there.
 */
export function decodeArray(bytes: Uint8Array, off: number, count: number, type: DType, little: boolean): NumArray {
  const size = DTYPE_SIZE[type];
  const ctor = NATIVE[type];
  if (ctor && (little === HOST_LITTLE || size === 1)) {
    // Copy the bytes out: this also aligns them.
    const start = bytes.byteOffset + off;
    return new ctor(bytes.buffer.slice(start, start + count * size) as ArrayBuffer);
  }
  const dv = new DataView(bytes.buffer, bytes.byteOffset + off, count * size);
  switch (type) {
    case 'int16': {
      const out = new Int16Array(count);
      for (let i = 0; i < count; i++) out[i] = dv.getInt16(2 * i, little);
      return out;
    }
    case 'uint16': {
      const out = new Uint16Array(count);
      for (let i = 0; i < count; i++) out[i] = dv.getUint16(2 * i, little);
      return out;
    }
    case 'int32': {
      const out = new Int32Array(count);
      for (let i = 0; i < count; i++) out[i] = dv.getInt32(4 * i, little);
      return out;
    }
    case 'uint32': {
      const out = new Uint32Array(count);
      for (let i = 0; i < count; i++) out[i] = dv.getUint32(4 * i, little);
      return out;
    }
    case 'float32': {
      const out = new Float32Array(count);
      for (let i = 0; i < count; i++) out[i] = dv.getFloat32(4 * i, little);
      return out;
    }
    case 'float64': {
      const out = new Float64Array(count);
      for (let i = 0; i < count; i++) out[i] = dv.getFloat64(8 * i, little);
      return out;
    }
    case 'int64':
    case 'uint64': {
      const out = new Float64Array(count);
      const signed = type === 'int64';
      for (let i = 0; i < count; i++) out[i] = get64(dv, 8 * i, little, signed);
      return out;
    }
    default:
      throw new Error(`unreachable: ${type}`);
  }
}

/** Decodes into a Float64Array (point coordinates). */
export function decodeFloat64(bytes: Uint8Array, off: number, count: number, type: DType, little: boolean): Float64Array {
  if (type === 'float32') {
    // The hot path for big meshes: no intermediate array.
    const out = new Float64Array(count);
    const dv = new DataView(bytes.buffer, bytes.byteOffset + off, count * 4);
    for (let i = 0; i < count; i++) out[i] = dv.getFloat32(4 * i, little);
    return out;
  }
  const a = decodeArray(bytes, off, count, type, little);
  return a instanceof Float64Array ? a : Float64Array.from(a);
}

/** Where a point id that does not fit uint32 was found (see ParsedMesh.badId). */
export interface BadId {
  position: number;
  value: number;
}

/**
 * Converts integer values to uint32 point ids; the first value that does not fit (negative,
 * too large, not an integer) is returned and stored as 0xffffffff.
 */
export function toIds(values: ArrayLike<number>, out: Uint32Array, outOff: number): BadId | undefined {
  let bad: BadId | undefined;
  for (let i = 0; i < values.length; i++) {
    const v = values[i];
    if (v >= 0 && v <= 0xfffffffe && Number.isInteger(v)) out[outOff + i] = v;
    else {
      out[outOff + i] = 0xffffffff;
      if (!bad) bad = { position: outOff + i, value: v };
    }
  }
  return bad;
}

/** Decodes integer ids directly into a Uint32Array (the hot path of cell connectivity). */
export function decodeIds(
  bytes: Uint8Array,
  off: number,
  count: number,
  type: DType,
  little: boolean,
): { ids: Uint32Array; bad?: BadId } {
  const ids = new Uint32Array(count);
  if (type === 'int32' || type === 'int64') {
    const dv = new DataView(bytes.buffer, bytes.byteOffset + off, count * DTYPE_SIZE[type]);
    let bad: BadId | undefined;
    const wide = type === 'int64';
    for (let i = 0; i < count; i++) {
      const v = wide ? get64(dv, 8 * i, little, true) : dv.getInt32(4 * i, little);
      if (v >= 0 && v <= 0xfffffffe) ids[i] = v;
      else {
        ids[i] = 0xffffffff;
        if (!bad) bad = { position: i, value: v };
      }
    }
    return { ids, bad };
  }
  const bad = toIds(decodeArray(bytes, off, count, type, little), ids, 0);
  return { ids, bad };
}
