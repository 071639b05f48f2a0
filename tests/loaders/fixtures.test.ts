/** The committed generated fixtures are exactly what tests/loaders/fixtures.ts writes. */
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import { generatedFixtures } from './fixtures';
import { FIXTURES } from './helpers';

describe('generated fixtures', () => {
  const files = generatedFixtures();
  if (process.env.UPDATE_FIXTURES === '1') {
    for (const [name, bytes] of files) writeFileSync(resolve(FIXTURES, name), bytes);
  }
  it.each([...files.keys()])('%s is up to date', (name) => {
    const path = resolve(FIXTURES, name);
    expect(existsSync(path), `${name} missing: run UPDATE_FIXTURES=1 npx vitest run tests/loaders/fixtures.test.ts`).toBe(true);
    expect(Buffer.from(readFileSync(path)).equals(Buffer.from(files.get(name)!))).toBe(true);
  });
});
