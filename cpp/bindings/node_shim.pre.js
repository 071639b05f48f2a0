// Emitted inside the module factory (--pre-js). Under Node the ES6 glue's
// start-up touches __dirname (and, to read files, require), which an ES module
// does not have. The TS wrapper always passes wasmBinary under Node, so
// neither is used to read the .wasm; these local bindings only keep start-up
// from throwing, and shadowing require keeps bundlers from treating the glue's
// require("fs") as a CommonJS import in browser builds.
var __dirname = '.';
var require =
  typeof process == 'object' && typeof process.getBuiltinModule == 'function'
    ? process.getBuiltinModule
    : function (name) {
        throw new Error('zsweep: require(' + name + ') is unavailable; pass wasmBinary');
      };
