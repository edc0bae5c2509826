/* png_palette.c: the indexed palette of a rendered figure, built from the
 * colours it was drawn with, and the test that it is faithful.
 *
 * A figure's pixels are, nearly all, one drawing colour over the background
 * at some coverage (antialiased edges, glyphs, thin lines faded by width).
 * So the palette holds the background, and for each drawing colour a ramp
 * of levels from the background to it; the level spacing is one step length
 * for the whole figure, so long ramps (dark ink) get more levels than short
 * ones (light grid). What is left over (crossings of two curves, a legend
 * box over a line) goes to the most frequent colours that the ramps miss.
 * The palette is used only when the image it gives is within
 * STV__PNG_MIN_PSNR of the RGB render and no text pixel is off by more than
 * STV__PNG_MAX_TEXT_ERR in any channel; otherwise the PNG stays RGB. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot.h"

#if STV__PNG_X86
#include <immintrin.h>
#endif

#define TABLE_BITS  16
#define TABLE_SIZE  (1u << TABLE_BITS)
#define MAX_UNIQUE  (TABLE_SIZE / 2) /* beyond this the image is not palette material */
#define RAMP_BUDGET 191              /* ramp entries; the rest (>= 64) are for misses */

int stv__colours_open(stv__colours *t)
{
    memset(t, 0, sizeof *t);
    t->key = calloc(TABLE_SIZE, sizeof *t->key); /* empty; emptied again by count_colours */
    t->id = malloc(TABLE_SIZE * sizeof *t->id);
    t->order = malloc(MAX_UNIQUE * sizeof *t->order);
    t->rgb = malloc(MAX_UNIQUE * sizeof *t->rgb);
    t->count = malloc(MAX_UNIQUE * sizeof *t->count);
    t->index = malloc(MAX_UNIQUE * sizeof *t->index);
    t->err = malloc(MAX_UNIQUE * sizeof *t->err);
    t->e2 = malloc(MAX_UNIQUE * sizeof *t->e2);
    t->miss = malloc(MAX_UNIQUE * sizeof *t->miss);
    if (!t->key || !t->id || !t->order || !t->rgb || !t->count || !t->index || !t->err || !t->e2 ||
        !t->miss) {
        stv__colours_close(t);
        return -1;
    }
    return 0;
}

void stv__colours_close(stv__colours *t)
{
    free(t->runs);
    free(t->rows);
    free(t->key);
    free(t->id);
    free(t->order);
    free(t->rgb);
    free(t->count);
    free(t->index);
    free(t->err);
    free(t->e2);
    free(t->miss);
    memset(t, 0, sizeof *t);
}

/* 0xRRGGBB of an RGBA pixel. */
static inline uint32_t px(const uint8_t *p)
{
    return (uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2];
}

/* The number of colour c (numbers go in first-seen order); a new colour
 * is added, -1 when there are too many. Colours are kept together by
 * number, not by slot, so what follows reads them in order. */
static inline int id_of(stv__colours *t, uint32_t c)
{
    uint32_t k = c + 1, h = (c * 2654435761u) >> (32 - TABLE_BITS);
    for (;;) {
        if (t->key[h] == k) return t->id[h];
        if (!t->key[h]) {
            if (t->n >= (int)MAX_UNIQUE) return -1;
            t->key[h] = k;
            t->id[h] = (uint16_t)t->n;
            t->order[t->n] = h;
            t->rgb[t->n] = c;
            t->count[t->n] = 0;
            return t->n++;
        }
        h = (h + 1) & (TABLE_SIZE - 1);
    }
}

static int grow_array(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap) return 0;
    size_t n = *cap ? *cap : 4096;
    while (n < need) n *= 2;
    void *q = realloc(*p, n * size);
    if (!q) return -1;
    *p = q;
    *cap = n;
    return 0;
}

/* The last colours looked up, direct-mapped on the pixel word, and their
 * numbers: antialiased edges go back and forth between a few colours,
 * whose slots in the big table would each be a cache miss. Word 0 (alpha
 * 0) is no pixel, so it marks an empty entry. */
#define CACHE_BITS 10
typedef struct cached {
    uint32_t w[1 << CACHE_BITS];
    uint16_t id[1 << CACHE_BITS];
} cached;

/* The number of the colour of the pixel at p, through the cache; -1 when
 * it is one too many. */
static inline int cached_id(stv__colours *t, cached *cache, const uint32_t *p)
{
    const uint32_t w = *p, h = (w * 2654435761u) >> (32 - CACHE_BITS);
    if (cache->w[h] != w) {
        int s = id_of(t, px((const uint8_t *)p));
        if (s < 0) return -1;
        cache->w[h] = w;
        cache->id[h] = (uint16_t)s;
    }
    return cache->id[h];
}

/* Where runs start among p[0..15]: bit i set when p[i] != p[i-1] (p[-1]
 * must be readable). The pixels are compared with themselves one pixel
 * back, a vector at a time, so a step costs the same for 16 short runs as
 * for one long one; the runs are then the set bits, not a scalar step
 * each. One version per instruction set (png_simd.c). */
static inline unsigned starts16_c(const uint32_t *p)
{
    /* most steps are inside one colour (a figure's white): all 16 pixels
     * equal to p[-1] is eight 64-bit compares */
    const uint64_t w2 = (uint64_t)p[-1] << 32 | p[-1];
    uint64_t a[8], d = 0;
    memcpy(a, p, sizeof a);
    for (int i = 0; i < 8; i++) d |= a[i] ^ w2;
    if (!d) return 0;
    unsigned m = 0;
    for (int i = 0; i < 16; i++) m |= (unsigned)(p[i] != p[i - 1]) << i;
    return m;
}

#if STV__PNG_X86
static inline unsigned starts16_sse2(const uint32_t *p)
{
    const __m128i *q = (const __m128i *)(const void *)p;
    const __m128i *r = (const __m128i *)(const void *)(p - 1);
    __m128i e0 = _mm_cmpeq_epi32(_mm_loadu_si128(q), _mm_loadu_si128(r));
    __m128i e1 = _mm_cmpeq_epi32(_mm_loadu_si128(q + 1), _mm_loadu_si128(r + 1));
    __m128i e2 = _mm_cmpeq_epi32(_mm_loadu_si128(q + 2), _mm_loadu_si128(r + 2));
    __m128i e3 = _mm_cmpeq_epi32(_mm_loadu_si128(q + 3), _mm_loadu_si128(r + 3));
    __m128i e = _mm_packs_epi16(_mm_packs_epi32(e0, e1), _mm_packs_epi32(e2, e3));
    return ~(unsigned)_mm_movemask_epi8(e) & 0xffffu;
}

__attribute__((target("avx2"))) static inline unsigned starts16_avx2(const uint32_t *p)
{
    const __m256i *q = (const __m256i *)(const void *)p;
    const __m256i *r = (const __m256i *)(const void *)(p - 1);
    __m256i e0 = _mm256_cmpeq_epi32(_mm256_loadu_si256(q), _mm256_loadu_si256(r));
    __m256i e1 = _mm256_cmpeq_epi32(_mm256_loadu_si256(q + 1), _mm256_loadu_si256(r + 1));
    unsigned m = (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(e0)) |
                 (unsigned)_mm256_movemask_ps(_mm256_castsi256_ps(e1)) << 8;
    return ~m & 0xffffu;
}
#endif

/* One row as runs, appended to t->runs and counted: the run starts found
 * 16 pixels at a time. Returns the number of runs, -1 when there are too
 * many colours. (The arrays are held in locals: stores through them would
 * otherwise make the compiler reload t's fields for every run.) Inlined
 * into one function per instruction set, with its starts16. */
static inline __attribute__((always_inline)) int scan_row(stv__colours *t, cached *cache,
                                                          const uint32_t *row, int W,
                                                          unsigned (*starts16)(const uint32_t *))
{
    uint16_t(*run)[2] = t->runs + t->nruns, (*const first)[2] = run;
    uint32_t *count = t->count;
    int start = 0, x = 1;
#define ADD_RUN(end)                                                                               \
    do {                                                                                           \
        int id_ = cached_id(t, cache, row + start);                                                \
        if (id_ < 0) return -1;                                                                    \
        count[id_] += (uint32_t)((end)-start);                                                     \
        (*run)[0] = (uint16_t)id_;                                                                 \
        (*run)[1] = (uint16_t)((end)-start);                                                       \
        run++;                                                                                     \
        start = (end);                                                                             \
    } while (0)
    for (; x + 16 <= W; x += 16)
        for (unsigned m = starts16(row + x); m; m &= m - 1) ADD_RUN(x + __builtin_ctz(m));
    if (x < W) { /* the last < 16 pixels: the 16 that end the row, less those seen */
        unsigned m = 0;
        if (W >= 17) {
            m = starts16(row + W - 16) >> (x - (W - 16));
        } else {
            for (int i = x; i < W; i++) m |= (unsigned)(row[i] != row[i - 1]) << (i - x);
        }
        for (; m; m &= m - 1) ADD_RUN(x + __builtin_ctz(m));
    }
    ADD_RUN(W);
#undef ADD_RUN
    return (int)(run - first);
}

typedef int (*scan_fn)(stv__colours *t, cached *cache, const uint32_t *row, int W);

static int scan_row_c(stv__colours *t, cached *cache, const uint32_t *row, int W)
{
    return scan_row(t, cache, row, W, starts16_c);
}

#if STV__PNG_X86
static int scan_row_sse2(stv__colours *t, cached *cache, const uint32_t *row, int W)
{
    return scan_row(t, cache, row, W, starts16_sse2);
}

__attribute__((target("avx2"))) static int scan_row_avx2(stv__colours *t, cached *cache,
                                                         const uint32_t *row, int W)
{
    return scan_row(t, cache, row, W, starts16_avx2);
}
#endif

static scan_fn scan_for(int level)
{
#if STV__PNG_X86
    if (level >= STV__SIMD_AVX2) return scan_row_avx2;
    if (level >= STV__SIMD_SSE2) return scan_row_sse2;
#endif
    (void)level;
    return scan_row_c;
}

/* Counts the distinct colours of an RGBA image (alpha 255, so equal words
 * are equal colours) and keeps it as runs; -1 when there are too many
 * colours or runs (shorter than 4 px on average: not palette material).
 * Rows are scanned in memory order, so first-seen order is reproducible.
 * A row equal to the one before it (a memcmp, before any scan) shares its
 * runs and only adds their counts. */
static int count_colours(stv__colours *t, const uint8_t *rgba, int W, int H)
{
    for (int i = 0; i < t->n; i++) t->key[t->order[i]] = 0; /* the last image's */
    t->n = 0;
    t->nruns = 0;
    const size_t max_runs = (size_t)W * (size_t)H / 4 + (size_t)W;
    if (grow_array((void **)&t->rows, &t->cap_rows, (size_t)H, sizeof *t->rows)) return -1;
    const uint32_t *img = (const uint32_t *)(const void *)rgba;
    cached cache;
    memset(cache.w, 0, sizeof cache.w);
    const scan_fn scan = scan_for(stv__png_simd(-1));
    int rc = 0;
    for (int y = 0; y < H; y++) {
        const uint32_t *row = img + (size_t)y * (size_t)W;
        if (t->nruns + (size_t)W > max_runs ||
            grow_array((void **)&t->runs, &t->cap_runs, t->nruns + (size_t)W, sizeof *t->runs)) {
            rc = -1;
            break;
        }
        if (y > 0 && !memcmp(row, row - W, (size_t)W * sizeof *row)) {
            const uint16_t(*r)[2] = t->runs + t->rows[y - 1][0];
            for (uint32_t k = 0; k < t->rows[y - 1][1]; k++) t->count[r[k][0]] += r[k][1];
            t->rows[y][0] = t->rows[y - 1][0];
            t->rows[y][1] = t->rows[y - 1][1];
            continue;
        }
        int n = scan(t, &cache, row, W);
        if (n < 0) {
            rc = -1;
            break;
        }
        t->rows[y][0] = (uint32_t)t->nruns;
        t->rows[y][1] = (uint32_t)n;
        t->nruns += (size_t)n;
    }
    return rc;
}

typedef struct ramp {
    int rgb[3];   /* the drawing colour (over the background) */
    int first, n; /* palette entries first..first+n-1 are levels 1..n */
    int d[3], dd; /* rgb - background, and its squared length */
} ramp;

static void set_entry(stv__palette *pal, int i, const int c[3])
{
    for (int k = 0; k < 3; k++) pal->rgb[i][k] = (uint8_t)c[k];
}

static int err2_of(const uint8_t *e, uint32_t c, int *maxerr)
{
    int d0 = (int)(c >> 16) - e[0], d1 = (int)(c >> 8 & 255) - e[1], d2 = (int)(c & 255) - e[2];
    int m = abs(d0) > abs(d1) ? abs(d0) : abs(d1);
    *maxerr = m > abs(d2) ? m : abs(d2);
    return d0 * d0 + d1 * d1 + d2 * d2;
}

/* lround(x) for 0 <= x < 2^31, inline (x - its integer part is exact). */
static inline int round_half_up(double x)
{
    int i = (int)x;
    return x - i >= 0.5 ? i + 1 : i;
}

/* Nearest ramp level of colour c: projects c onto each ramp's line (the
 * first of equals, the background before any). Every entry of a ramp lies
 * within sqrt(3)/2 of its line (each channel is rounded), so the error to
 * a ramp whose line is farther from c than that plus the square root of
 * the best error so far is larger than the best: its level is not computed
 * (0.8661 > sqrt(3)/2 leaves room for the doubles' rounding). */
static void nearest_on_ramps(const stv__palette *pal, const ramp *rp, int nr, uint32_t c,
                             int *best_i, int *best_e2, int *best_max)
{
    const uint8_t *bg = pal->rgb[0];
    const int w[3] = {(int)(c >> 16) - bg[0], (int)(c >> 8 & 255) - bg[1], (int)(c & 255) - bg[2]};
    const double ww = (double)w[0] * w[0] + (double)w[1] * w[1] + (double)w[2] * w[2];
    int bm, be = err2_of(bg, c, &bm), bi = 0;
    double reach = sqrt((double)be) + 0.8661, reach2 = reach * reach;
    for (int r = 0; r < nr && be; r++) {
        int dw = rp[r].d[0] * w[0] + rp[r].d[1] * w[1] + rp[r].d[2] * w[2];
        if (dw <= 0 || !rp[r].dd) continue;
        /* dd * (squared distance to the line), exact in a double (< 2^53) */
        if (rp[r].dd * ww - (double)dw * dw > reach2 * rp[r].dd) continue;
        int lv = round_half_up((double)dw / rp[r].dd * rp[r].n);
        if (lv < 1) lv = 1;
        if (lv > rp[r].n) lv = rp[r].n;
        int i = rp[r].first + lv - 1, m, e2 = err2_of(pal->rgb[i], c, &m);
        if (e2 < be) {
            be = e2;
            bm = m;
            bi = i;
            reach = sqrt((double)be) + 0.8661;
            reach2 = reach * reach;
        }
    }
    *best_i = bi;
    *best_e2 = be;
    *best_max = bm;
}

/* Most frequent first; equal counts by colour, so the palette is deterministic. */
static int by_count(const void *a, const void *b)
{
    const stv__colour_count *x = a, *y = b;
    if (x->count != y->count) return x->count > y->count ? -1 : 1;
    return x->rgb < y->rgb ? -1 : x->rgb > y->rgb;
}

/* Puts the k first (by_count) of v[0..n-1] in front, sorted; the rest in
 * any order (only the extra entries' order matters, and the order is a
 * total one, so the result is the same as a full sort's). */
static void sort_first(stv__colour_count *v, int n, int k)
{
    int lo = 0, hi = n - 1;
    while (lo < hi && k < n) { /* quickselect: v[k-1] in place, the first k before it */
        stv__colour_count p = v[lo + (hi - lo) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (by_count(&v[i], &p) < 0) i++;
            while (by_count(&v[j], &p) > 0) j--;
            if (i <= j) {
                stv__colour_count tmp = v[i];
                v[i++] = v[j];
                v[j--] = tmp;
            }
        }
        if (k - 1 <= j)
            hi = j;
        else if (k - 1 >= i)
            lo = i;
        else
            break;
    }
    qsort(v, (size_t)(k < n ? k : n), sizeof *v, by_count);
}

/* The extra palette entries as floats, a channel an array, padded to a
 * multiple of 8 with entries far from every colour. */
typedef struct extras {
    float r[256], g[256], b[256];
    int n;
} extras;

/* The first extra entry nearer to colour c than e2 (squared error), or -1:
 * the squared errors to all of them and their least in one vector loop (in
 * float, exact: they are integers below 2^18), then the first entry with
 * that error. One version per instruction set (png_simd.c). */
typedef int (*nearest_fn)(const extras *x, uint32_t c, float e2);

static int nearest_c(const extras *x, uint32_t c, float e2)
{
    const float c0 = (float)(c >> 16), c1 = (float)(c >> 8 & 255), c2 = (float)(c & 255);
    float least = INFINITY;
    int best = -1;
    for (int j = 0; j < x->n; j++) {
        float e = (x->r[j] - c0) * (x->r[j] - c0) + (x->g[j] - c1) * (x->g[j] - c1) +
                  (x->b[j] - c2) * (x->b[j] - c2);
        if (e < least) least = e, best = j;
    }
    return least < e2 ? best : -1;
}

#if STV__PNG_X86
static int nearest_sse2(const extras *x, uint32_t c, float e2)
{
    const __m128 c0 = _mm_set1_ps((float)(c >> 16)), c1 = _mm_set1_ps((float)(c >> 8 & 255)),
                 c2 = _mm_set1_ps((float)(c & 255));
    __m128 least = _mm_set1_ps(INFINITY);
    float e[256];
    for (int j = 0; j < x->n; j += 4) {
        __m128 d0 = _mm_sub_ps(_mm_loadu_ps(x->r + j), c0);
        __m128 d1 = _mm_sub_ps(_mm_loadu_ps(x->g + j), c1);
        __m128 d2 = _mm_sub_ps(_mm_loadu_ps(x->b + j), c2);
        __m128 v =
            _mm_add_ps(_mm_add_ps(_mm_mul_ps(d0, d0), _mm_mul_ps(d1, d1)), _mm_mul_ps(d2, d2));
        _mm_storeu_ps(e + j, v);
        least = _mm_min_ps(least, v);
    }
    least = _mm_min_ps(least, _mm_shuffle_ps(least, least, _MM_SHUFFLE(1, 0, 3, 2)));
    least = _mm_min_ps(least, _mm_shuffle_ps(least, least, _MM_SHUFFLE(2, 3, 0, 1)));
    if (!(_mm_cvtss_f32(least) < e2)) return -1;
    for (int j = 0;; j += 4) {
        int m = _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(e + j), least));
        if (m) return j + __builtin_ctz((unsigned)m);
    }
}

__attribute__((target("avx2"))) static int nearest_avx2(const extras *x, uint32_t c, float e2)
{
    const __m256 c0 = _mm256_set1_ps((float)(c >> 16)), c1 = _mm256_set1_ps((float)(c >> 8 & 255)),
                 c2 = _mm256_set1_ps((float)(c & 255));
    __m256 least = _mm256_set1_ps(INFINITY);
    float e[256];
    for (int j = 0; j < x->n; j += 8) {
        /* no fused multiply-add: the same roundings as the other versions
         * (exact anyway, but then plainly so) */
        __m256 d0 = _mm256_sub_ps(_mm256_loadu_ps(x->r + j), c0);
        __m256 d1 = _mm256_sub_ps(_mm256_loadu_ps(x->g + j), c1);
        __m256 d2 = _mm256_sub_ps(_mm256_loadu_ps(x->b + j), c2);
        __m256 v = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(d0, d0), _mm256_mul_ps(d1, d1)),
                                 _mm256_mul_ps(d2, d2));
        _mm256_storeu_ps(e + j, v);
        least = _mm256_min_ps(least, v);
    }
    least = _mm256_min_ps(least, _mm256_permute2f128_ps(least, least, 1));
    least = _mm256_min_ps(least, _mm256_shuffle_ps(least, least, _MM_SHUFFLE(1, 0, 3, 2)));
    least = _mm256_min_ps(least, _mm256_shuffle_ps(least, least, _MM_SHUFFLE(2, 3, 0, 1)));
    if (!(_mm256_cvtss_f32(least) < e2)) return -1;
    for (int j = 0;; j += 8) {
        int m = _mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(e + j), least, _CMP_EQ_OQ));
        if (m) return j + __builtin_ctz((unsigned)m);
    }
}
#endif

static nearest_fn nearest_for(int level)
{
#if STV__PNG_X86
    if (level >= STV__SIMD_AVX2) return nearest_avx2;
    if (level >= STV__SIMD_SSE2) return nearest_sse2;
#endif
    (void)level;
    return nearest_c;
}

/* Builds the palette for the counted colours; fills t->index/t->err. */
static void build(stv__colours *t, const uint32_t *keys, int nkeys, stv__palette *pal)
{
    if (t->n <= 256) { /* few colours: the exact palette, lossless */
        for (int i = 0; i < t->n; i++) {
            uint32_t c = t->rgb[i];
            pal->rgb[i][0] = (uint8_t)(c >> 16);
            pal->rgb[i][1] = (uint8_t)(c >> 8);
            pal->rgb[i][2] = (uint8_t)c;
            t->index[i] = (uint8_t)i;
            t->err[i] = 0;
        }
        pal->n = t->n;
        return;
    }
    int bg[3] = {(int)(keys[0] >> 16), (int)(keys[0] >> 8 & 255), (int)(keys[0] & 255)};
    set_entry(pal, 0, bg);
    ramp rp[RAMP_BUDGET];
    int nr = 0;
    double len[RAMP_BUDGET], total = 0;
    for (int k = 1; k < nkeys && nr < RAMP_BUDGET; k++) {
        int c[3] = {(int)(keys[k] >> 16), (int)(keys[k] >> 8 & 255), (int)(keys[k] & 255)};
        double l = sqrt((double)((c[0] - bg[0]) * (c[0] - bg[0]) + (c[1] - bg[1]) * (c[1] - bg[1]) +
                                 (c[2] - bg[2]) * (c[2] - bg[2])));
        if (l < 1) continue;
        memcpy(rp[nr].rgb, c, sizeof c);
        len[nr] = l;
        total += l;
        nr++;
    }
    /* one step length for all ramps: the smallest that fits the budget */
    int used = 0;
    if (nr) {
        double step = total / (RAMP_BUDGET - nr);
        for (;; step *= 1.05) {
            used = 0;
            for (int r = 0; r < nr; r++) used += (int)ceil(len[r] / step);
            if (used <= RAMP_BUDGET) break;
        }
        int next = 1;
        for (int r = 0; r < nr; r++) {
            rp[r].n = (int)ceil(len[r] / step);
            rp[r].first = next;
            rp[r].dd = 0;
            for (int k = 0; k < 3; k++) {
                rp[r].d[k] = rp[r].rgb[k] - bg[k];
                rp[r].dd += rp[r].d[k] * rp[r].d[k];
            }
            for (int lv = 1; lv <= rp[r].n; lv++) {
                int c[3];
                for (int k = 0; k < 3; k++)
                    c[k] = bg[k] + (int)lround((double)(rp[r].rgb[k] - bg[k]) * lv / rp[r].n);
                set_entry(pal, next++, c);
            }
        }
        used = next - 1;
    }
    int n = 1 + used;
    stv__colour_count *miss = t->miss;
    int nmiss = 0;
    for (int i = 0; i < t->n; i++) {
        int bi, e2, m;
        nearest_on_ramps(pal, rp, nr, t->rgb[i], &bi, &e2, &m);
        t->index[i] = (uint8_t)bi;
        t->err[i] = (uint8_t)m;
        t->e2[i] = e2;
        if (m > 2) miss[nmiss++] = (stv__colour_count){t->count[i], t->rgb[i], (uint32_t)i};
    }
    if (nmiss) {
        sort_first(miss, nmiss, 256 - n);
        int first_extra = n;
        for (int i = 0; i < nmiss && n < 256; i++) {
            uint32_t c = miss[i].rgb;
            int e[3] = {(int)(c >> 16), (int)(c >> 8 & 255), (int)(c & 255)};
            set_entry(pal, n++, e);
        }
        /* every missed colour takes the nearest of the extra entries if
         * nearer (the first of equals) */
        int ne = n - first_extra;
        extras x;
        for (int j = 0; j < ne; j++) {
            x.r[j] = pal->rgb[first_extra + j][0];
            x.g[j] = pal->rgb[first_extra + j][1];
            x.b[j] = pal->rgb[first_extra + j][2];
        }
        x.n = (ne + 7) & ~7;
        for (int j = ne; j < x.n; j++) x.r[j] = x.g[j] = x.b[j] = 1e6f; /* never the least */
        const nearest_fn nearest = nearest_for(stv__png_simd(-1));
        for (int i = 0; i < nmiss; i++) {
            uint32_t s = miss[i].id, c = miss[i].rgb;
            int bj = nearest(&x, c, (float)t->e2[s]);
            if (bj < 0) continue; /* no extra entry is nearer */
            int m;
            t->e2[s] = err2_of(pal->rgb[first_extra + bj], c, &m);
            t->err[s] = (uint8_t)m;
            t->index[s] = (uint8_t)(first_extra + bj);
        }
    }
    pal->n = n;
}

/* Largest channel error of the indexed image inside the glyph boxes. */
static int text_error(stv__colours *t, const uint8_t *rgba, int W, int H, const int *boxes,
                      size_t nboxes)
{
    int worst = 0;
    const uint32_t *img = (const uint32_t *)(const void *)rgba;
    /* each pixel word's error, direct-mapped as in count_colours: a glyph's
     * edge goes back and forth between a few colours */
    cached cache;
    memset(cache.w, 0, sizeof cache.w);
    const uint8_t *err = t->err;
    for (size_t b = 0; b < nboxes; b++) {
        const int *q = boxes + 4 * b; /* x0, y0, x1, y1, top-left origin, exclusive */
        int x0 = q[0] < 0 ? 0 : q[0], x1 = q[2] > W ? W : q[2];
        int y0 = q[1] < 0 ? 0 : q[1], y1 = q[3] > H ? H : q[3];
        if (x0 >= x1) continue; /* off the canvas: row[x0] would be past the row */
        for (int y = y0; y < y1; y++) {
            const uint32_t *row = img + (size_t)(H - 1 - y) * (size_t)W;
            uint32_t last = row[x0] ^ 1u;
            for (int x = x0; x < x1; x++) {
                if (row[x] == last) continue;
                last = row[x];
                int s = cached_id(t, &cache, row + x); /* every colour is counted: s >= 0 */
                if (s >= 0 && err[s] > worst) worst = err[s];
            }
        }
    }
    return worst;
}

int stv__palette_try(stv__colours *t, const stv__palette_in *in, stv__palette *pal, uint8_t *img,
                     stv__palette_info *info)
{
    int W = in->width, H = in->height;
    memset(info, 0, sizeof *info);
    info->psnr = INFINITY;
    if (count_colours(t, in->rgba, W, H)) {
        info->unique = -1;
        return 0;
    }
    info->unique = t->n;
    build(t, in->keys, in->nkeys, pal);
    double sse = 0;
    int worst = 0;
    for (int i = 0; i < t->n; i++) {
        sse += (double)t->count[i] * (t->n <= 256 ? 0 : t->e2[i]);
        if (t->n > 256 && t->err[i] > worst) worst = t->err[i];
    }
    if (sse > 0) info->psnr = 10 * log10(255.0 * 255.0 * 3.0 * W * H / sse);
    /* no colour beyond the text bound: no glyph pixel can be */
    info->text_err = worst <= STV__PNG_MAX_TEXT_ERR
                         ? worst
                         : text_error(t, in->rgba, W, H, in->boxes, in->nboxes);
    if (info->psnr < STV__PNG_MIN_PSNR || info->text_err > STV__PNG_MAX_TEXT_ERR) return 0;
    /* the filtered image, top row first: filter byte 0 (none), then one
     * index per pixel, expanded from the runs */
    const uint8_t *end = img + (size_t)H * (size_t)(W + 1), *index = t->index;
    for (int y = 0; y < H; y++) {
        int m = H - 1 - y; /* memory row (GL rows are bottom-up) */
        uint8_t *o = img + (size_t)y * (size_t)(W + 1);
        *o++ = 0;
        if (y > 0 && t->rows[m][0] == t->rows[m + 1][0]) { /* same runs as the row above */
            memcpy(o, o - (W + 1), (size_t)W);
            continue;
        }
        /* the arrays in locals: every byte stored could alias t's fields */
        const uint16_t(*r)[2] = t->runs + t->rows[m][0];
        const uint32_t nr = t->rows[m][1];
        if (end - (o + W) < 64) { /* the last rows: nothing may go past the image */
            for (uint32_t k = 0; k < nr; o += r[k++][1]) memset(o, index[r[k][0]], r[k][1]);
            continue;
        }
        for (uint32_t k = 0; k < nr; k++) {
            /* a run as 16 or 64 bytes of its index, stored whole: what goes
             * past its end is written over by the runs and rows after it */
            const uint64_t v8 = index[r[k][0]] * 0x0101010101010101ull;
            const int n = r[k][1];
            memcpy(o, &v8, 8);
            memcpy(o + 8, &v8, 8);
            if (n > 64) {
                memset(o + 16, (int)(v8 & 255), (size_t)n - 16);
            } else if (n > 16) {
                for (int j = 16; j < 64; j += 8) memcpy(o + j, &v8, 8);
            }
            o += n;
        }
    }
    info->indexed = 1;
    return 1;
}
