// Numeric arrays of the scene document (datasets/README.md, "Viewer scene documents"): either a
// JSON array of numbers or "f32:"/"f64:" + base64 of little-endian values. Large tracks arrive
// as base64 so that a 30-minute session decodes into one typed array instead of millions of
// JS numbers; nothing downstream makes per-sample objects.

function base64Bytes(text) {
  // Chromium 140+ decodes natively (several times faster than the atob loop on 100 MB).
  if (typeof Uint8Array.fromBase64 === "function") return Uint8Array.fromBase64(text);
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

function littleEndianHost() {
  return new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;
}

function typedFromBytes(bytes, Type) {
  const size = Type.BYTES_PER_ELEMENT;
  if (bytes.byteLength % size !== 0) {
    throw new Error(`numeric array: ${bytes.byteLength} bytes is not a multiple of ${size}`);
  }
  if (!littleEndianHost()) {
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const out = new Type(bytes.byteLength / size);
    for (let i = 0; i < out.length; i++) {
      out[i] = size === 4 ? view.getFloat32(i * 4, true) : view.getFloat64(i * 8, true);
    }
    return out;
  }
  // A fresh buffer from fromBase64/atob starts at offset 0, so the view needs no copy.
  if (bytes.byteOffset % size === 0) {
    return new Type(bytes.buffer, bytes.byteOffset, bytes.byteLength / size);
  }
  return new Type(bytes.slice().buffer);
}

// Returns a Float32Array or Float64Array (never a JS array) for any accepted encoding.
export function numbers(value, what = "numeric array") {
  if (value == null) return null;
  if (typeof value === "string") {
    if (value.startsWith("f32:")) return typedFromBytes(base64Bytes(value.slice(4)), Float32Array);
    if (value.startsWith("f64:")) return typedFromBytes(base64Bytes(value.slice(4)), Float64Array);
    throw new Error(`${what}: a string must start with "f32:" or "f64:"`);
  }
  if (Array.isArray(value)) {
    const out = new Float64Array(value.length);
    for (let i = 0; i < value.length; i++) {
      const x = value[i];
      if (typeof x !== "number") throw new Error(`${what}[${i}]: not a number`);
      out[i] = x;
    }
    return out;
  }
  throw new Error(`${what}: expected an array of numbers or an "f32:"/"f64:" string`);
}

// Checks that a decoded array holds whole tuples of `stride` values.
export function tuples(value, stride, what) {
  const a = numbers(value, what);
  if (a && a.length % stride !== 0) {
    throw new Error(`${what}: ${a.length} values is not a multiple of ${stride}`);
  }
  return a;
}
