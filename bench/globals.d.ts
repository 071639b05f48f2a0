// What the accuracy benchmark's page (bench/lib/browser/page.mjs) puts on window for its
// Node driver (bench/lib/runners.mjs). The speed page's zsBench is typed in bench.ts.
export {};

declare global {
  interface Window {
    zsBenchReady?: boolean;
  }
}
