# astro: not built yet
