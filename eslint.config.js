// ESLint (flat config) for the TypeScript and JavaScript sources: eslint's recommended rules,
// typescript-eslint's strict set, and three rules on promises that need type information
// (typescript-eslint runs typescript 6 from the tools/lint workspace, see its package.json;
// tsc 7 does the type checking proper).
// Formatting is prettier's (`npm run lint` runs both).
import { globals, js, tseslint } from 'zsweep-lint';

export default tseslint.config(
  {
    ignores: [
      'node_modules/',
      'dist/',
      'build/',
      'build-*/',
      '.cache/',
      'test-results/',
      'playwright-report/',
      'out/',
      'public/',
      'cpp/',
      'bench/results/',
      'tests/loaders/fixtures/',
      'tools/lint/node_modules/',
    ],
  },
  js.configs.recommended,
  tseslint.configs.strict,
  {
    languageOptions: { ecmaVersion: 2022, sourceType: 'module' },
    linterOptions: { reportUnusedDisableDirectives: 'error' },
    rules: {
      // Unused parameters named _x document an interface (a stub, a callback's signature).
      '@typescript-eslint/no-unused-vars': [
        'error',
        { argsIgnorePattern: '^_', varsIgnorePattern: '^_', caughtErrors: 'none', ignoreRestSiblings: true },
      ],
      // `x!` is used where a preceding check or the format guarantees the value; tsc checks the rest.
      '@typescript-eslint/no-non-null-assertion': 'off',
      eqeqeq: ['error', 'always', { null: 'ignore' }],
      'no-var': 'error',
      'prefer-const': 'error',
    },
  },
  // With type information (typescript 6's checker over tsconfig.json): promises that are
  // neither awaited nor handed on, and promises where a callback's return is ignored, lose
  // their errors.
  {
    files: ['web/**/*.ts', 'tests/**/*.ts'],
    languageOptions: { parserOptions: { projectService: true, tsconfigRootDir: import.meta.dirname } },
    rules: {
      '@typescript-eslint/no-floating-promises': 'error',
      '@typescript-eslint/no-misused-promises': 'error',
      '@typescript-eslint/await-thenable': 'error',
    },
  },
  // Browser code: the viewer, widgets, demo and the workers; and the Node scripts whose
  // functions run in a page through Playwright's page.evaluate.
  {
    files: [
      'web/**/*.ts',
      'bench/**/browser/**',
      'tests/browser/fixtures/**/*.js',
      'bench/lib/runners.mjs',
      'bench/speed/lib/browser.mjs',
    ],
    languageOptions: { globals: { ...globals.browser, ...globals.worker } },
  },
  // Node: the CLI, loaders (also Node), tests, benchmarks, scripts, configs.
  {
    files: ['**/*.{js,mjs,cjs}', 'tests/**/*.ts', 'bench/**', 'scripts/**', 'fuzz/**', '*.config.ts'],
    ignores: ['tests/browser/fixtures/**/*.js'],
    languageOptions: { globals: { ...globals.node } },
  },
  // Tests delete keys on purpose, to make the inputs they feed invalid.
  {
    files: ['tests/**/*.ts'],
    rules: { '@typescript-eslint/no-dynamic-delete': 'off' },
  },
  // The Emscripten pre-js shims run inside the generated glue (Module, require from it).
  {
    files: ['cpp/bindings/*.js'],
    languageOptions: { sourceType: 'script', globals: { ...globals.node, Module: 'writable' } },
  },
);
