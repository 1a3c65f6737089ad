# tests/astro: not built yet
