#!/usr/bin/env node
// Launcher of the zsweep command line; the CLI itself is web/cli/, built to
// dist/lib/cli.js by `npm run build`.
import { existsSync } from 'node:fs';

const cli = new URL('../dist/lib/cli.js', import.meta.url);
if (!existsSync(cli)) {
  process.stderr.write('zsweep: not built yet; run "npm run build" first\n');
  process.exit(1);
}
const { main } = await import(cli.href);
const status = await main(process.argv.slice(2));
// Exit even when something still holds the event loop (seen: the pthread module's workers after
// the module failed to start kept the process alive), once stdout and stderr are flushed.
const flushed = (stream) => new Promise((done) => stream.write('', done));
await Promise.all([flushed(process.stdout), flushed(process.stderr)]);
process.exit(status);
