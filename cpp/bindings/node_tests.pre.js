// Pre-js of zsweep_tests_wasm.cjs (CommonJS, Node only). Emscripten 3.1.6 hands
// the .wasm path to Node's global fetch, which takes no file paths: read it here.
Module['wasmBinary'] = require('fs').readFileSync(require('path').join(__dirname, 'zsweep_tests_wasm.wasm'));
