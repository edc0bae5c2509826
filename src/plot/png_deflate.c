/* png_deflate.c: a zlib stream for the rows of an indexed figure, made
 * from what such an image is: runs of one colour, rows that repeat the row
 * above, and glyphs drawn before. So a match is looked for at distance 1,
 * at the row above, and where a small hash of the next 4 bytes was last
 * seen, each by comparing words; positions inside a match are skipped, not
 * hashed, so the cost goes with the number of runs rather than of pixels
 * (a general deflate such as libdeflate hashes every byte). Greedy parse;
 * the literals and matches go out in dynamic Huffman blocks (RFC 1951) in
 * the zlib wrapper (RFC 1950). libdeflate stays for RGB images and for
 * anything this cannot take. */
#include <stdlib.h>
#include <string.h>

#include <libdeflate.h>

#include "plot/plot.h"

#if STV__PNG_X86
#include <immintrin.h>
#endif

#define MIN_MATCH 3
#define MAX_MATCH 258
#define MAX_DIST  32768
#define BLOCK     (1 << 13) /* items per Huffman block: of 4K..64K, 8K measured smallest */
#define NLITLEN   286
#define NDIST     30
#define NCLEN     19

/* One literal (dist 0, len = the byte) or one match. */
typedef struct item {
    uint16_t len, dist;
} item;

#define HASH_BITS 12 /* 4K entries: 10 and 14 bits measured within 0.5 % in size */

struct stv__zrows {
    item it[BLOCK];
    uint32_t len_sym[MAX_MATCH + 1]; /* a length's symbol | extra bits << 16 | their count << 24 */
    uint32_t head[1 << HASH_BITS];   /* 1 + the last position of a 4-byte hash */
    /* a distance's symbol: dist_sym[d - 1] below 257, else dist_sym[256 +
     * ((d - 1) >> 7)] (zlib's table); each symbol's first distance - 1 and
     * number of extra bits */
    uint8_t dist_sym[512];
    uint16_t dist_base[NDIST];
    uint8_t dist_extra[NDIST];
};

static inline void len_code(int len, int *sym, int *nextra, int *extra);
static inline void dist_code(int dist, int *sym, int *nextra, int *extra);

stv__zrows *stv__zrows_new(void)
{
    stv__zrows *z = calloc(1, sizeof(stv__zrows));
    if (!z) return NULL;
    for (int l = MIN_MATCH; l <= MAX_MATCH; l++) {
        int s, ne, ex;
        len_code(l, &s, &ne, &ex);
        z->len_sym[l] = (uint32_t)s | (uint32_t)ex << 16 | (uint32_t)ne << 24;
    }
    for (int k = 0; k < 512; k++) { /* every symbol's first distance is one of these */
        int v = k < 256 ? k : (k - 256) * 128, s, ne, ex;
        dist_code(v + 1, &s, &ne, &ex);
        z->dist_sym[k] = (uint8_t)s;
        if (!ex) z->dist_base[s] = (uint16_t)v, z->dist_extra[s] = (uint8_t)ne;
    }
    return z;
}

void stv__zrows_free(stv__zrows *z)
{
    free(z);
}

/* Length 3..258 as symbol 257..285 and extra bits. */
static inline void len_code(int len, int *sym, int *nextra, int *extra)
{
    int l = len - MIN_MATCH;
    if (l < 8) {
        *sym = 257 + l;
        *nextra = *extra = 0;
    } else if (l == 255) {
        *sym = 285;
        *nextra = *extra = 0;
    } else {
        int e = 31 - __builtin_clz((unsigned)l) - 2, hi = (l >> e) & 3;
        *sym = 257 + 4 * (e + 1) + hi;
        *nextra = e;
        *extra = l - ((4 + hi) << e);
    }
}

/* Distance 1..32768 as symbol 0..29 and extra bits. */
static inline void dist_code(int dist, int *sym, int *nextra, int *extra)
{
    int v = dist - 1;
    if (v < 4) {
        *sym = v;
        *nextra = *extra = 0;
    } else {
        int b = 31 - __builtin_clz((unsigned)v), hi = (v >> (b - 1)) & 1;
        *sym = 2 * b + hi;
        *nextra = b - 1;
        *extra = v - ((2 + hi) << (b - 1));
    }
}

/* How many bytes from a equal those from b, up to max: most matches here
 * are long (white, the row above), so a vector of bytes a step. One
 * version per instruction set (png_simd.c): 8 bytes (a 64-bit word), 16
 * (SSE2) or 32 (AVX2); each ends in the 8-byte and 1-byte steps. */
static inline int match_tail(const uint8_t *a, const uint8_t *b, int n, int max)
{
    for (uint64_t x, y; n + 8 <= max; n += 8) {
        memcpy(&x, a + n, 8);
        memcpy(&y, b + n, 8);
        if (x != y) {
            uint64_t d = x ^ y; /* the first differing byte (little-endian) */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
            return n + (__builtin_clzll(d) >> 3);
#else
            return n + (__builtin_ctzll(d) >> 3);
#endif
        }
    }
    while (n < max && a[n] == b[n]) n++;
    return n;
}

static inline int match_len_c(const uint8_t *a, const uint8_t *b, int max)
{
    return match_tail(a, b, 0, max);
}

#if STV__PNG_X86
static inline int match_len_sse2(const uint8_t *a, const uint8_t *b, int max)
{
    int n = 0;
    for (; n + 16 <= max; n += 16) {
        __m128i x = _mm_loadu_si128((const __m128i *)(const void *)(a + n));
        __m128i y = _mm_loadu_si128((const __m128i *)(const void *)(b + n));
        unsigned m = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(x, y)) ^ 0xffffu;
        if (m) return n + __builtin_ctz(m);
    }
    return match_tail(a, b, n, max);
}

__attribute__((target("avx2"))) static inline int match_len_avx2(const uint8_t *a, const uint8_t *b,
                                                                 int max)
{
    int n = 0;
    for (; n + 32 <= max; n += 32) {
        __m256i x = _mm256_loadu_si256((const __m256i *)(const void *)(a + n));
        __m256i y = _mm256_loadu_si256((const __m256i *)(const void *)(b + n));
        unsigned m = ~(unsigned)_mm256_movemask_epi8(_mm256_cmpeq_epi8(x, y));
        if (m) return n + __builtin_ctz(m);
    }
    return match_tail(a, b, n, max);
}
#endif

/* Huffman code lengths (at most limit bits) for freq[0..n-1]; symbols of
 * frequency 0 get length 0. Frequencies are halved until the tree fits:
 * deterministic, and the loss is small for the few long codes. */
static void code_lengths(const uint32_t *freq0, int n, int limit, uint8_t *len)
{
    uint32_t freq[NLITLEN];
    int sym[NLITLEN], parent[2 * NLITLEN], m = 0;
    uint32_t w[2 * NLITLEN];
    memcpy(freq, freq0, (size_t)n * sizeof *freq);
    memset(len, 0, (size_t)n);
    for (;;) {
        m = 0;
        for (int i = 0; i < n; i++)
            if (freq[i]) sym[m++] = i;
        if (m == 1) { /* one symbol still needs a one-bit code */
            len[sym[0]] = 1;
            return;
        }
        /* sort by frequency, then symbol: the key freq << 9 | symbol (a
         * frequency is at most BLOCK, so 23 bits), three byte-wise radix
         * passes (an insertion sort was most of this function's time) */
        uint32_t key[NLITLEN], tmp[NLITLEN];
        for (int i = 0; i < m; i++) key[i] = freq[sym[i]] << 9 | (uint32_t)sym[i];
        for (int shift = 0; shift < 24; shift += 8) {
            int pos[257] = {0};
            for (int i = 0; i < m; i++) pos[(key[i] >> shift & 255) + 1]++;
            for (int d = 1; d < 257; d++) pos[d] += pos[d - 1];
            for (int i = 0; i < m; i++) tmp[pos[key[i] >> shift & 255]++] = key[i];
            memcpy(key, tmp, (size_t)m * sizeof *key);
        }
        for (int i = 0; i < m; i++) sym[i] = (int)(key[i] & 511);
        /* two queues: leaves 0..m-1 in order, internal nodes m.. as made */
        for (int i = 0; i < m; i++) w[i] = freq[sym[i]];
        int leaf = 0, node = m, next = m;
        for (int k = 0; k < m - 1; k++) {
            int pick[2];
            for (int j = 0; j < 2; j++) {
                if (leaf < m && (node >= next || w[leaf] <= w[node]))
                    pick[j] = leaf++;
                else
                    pick[j] = node++;
            }
            w[next] = w[pick[0]] + w[pick[1]];
            parent[pick[0]] = parent[pick[1]] = next++;
        }
        int depth[2 * NLITLEN], worst = 0;
        depth[next - 1] = 0;
        for (int i = next - 2; i >= 0; i--) depth[i] = depth[parent[i]] + 1;
        for (int i = 0; i < m; i++)
            if (depth[i] > worst) worst = depth[i];
        if (worst <= limit) {
            for (int i = 0; i < m; i++) len[sym[i]] = (uint8_t)depth[i];
            return;
        }
        for (int i = 0; i < n; i++)
            if (freq[i]) freq[i] = (freq[i] + 1) / 2;
    }
}

/* Canonical codes (RFC 1951 3.2.2), bit-reversed for LSB-first output. */
static void canonical(const uint8_t *len, int n, uint16_t *code)
{
    int count[16] = {0}, next[16];
    for (int i = 0; i < n; i++) count[len[i]]++;
    count[0] = 0;
    int c = 0;
    for (int b = 1; b < 16; b++) {
        c = (c + count[b - 1]) << 1;
        next[b] = c;
    }
    for (int i = 0; i < n; i++) {
        if (!len[i]) continue;
        unsigned v = (unsigned)next[len[i]]++; /* its len bits reversed: all 16, then shifted */
        v = (v >> 1 & 0x5555u) | (v & 0x5555u) << 1;
        v = (v >> 2 & 0x3333u) | (v & 0x3333u) << 2;
        v = (v >> 4 & 0x0f0fu) | (v & 0x0f0fu) << 4;
        v = (v >> 8 & 0x00ffu) | (v & 0x00ffu) << 8;
        code[i] = (uint16_t)(v >> (16 - len[i]));
    }
}

typedef struct bits {
    uint8_t *p, *end;
    uint64_t acc;
    int n, full;
} bits;

/* The 8 bytes of v at p, least significant first. */
static inline void store_le64(uint8_t *p, uint64_t v)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    v = __builtin_bswap64(v);
#endif
    memcpy(p, &v, 8);
}

/* The symbol of distance d (1..32768). */
static inline int dist_sym(const stv__zrows *z, int d)
{
    int v = d - 1;
    return z->dist_sym[v < 256 ? v : 256 + (v >> 7)];
}

static inline void put(bits *b, uint32_t v, int n)
{
    b->acc |= (uint64_t)v << b->n;
    b->n += n;
    if (b->n >= 32) {
        if (b->end - b->p < 4) {
            b->full = 1; /* the caller gives up on this stream */
        } else {
            uint32_t o = (uint32_t)b->acc;
            b->p[0] = (uint8_t)o;
            b->p[1] = (uint8_t)(o >> 8);
            b->p[2] = (uint8_t)(o >> 16);
            b->p[3] = (uint8_t)(o >> 24);
            b->p += 4;
        }
        b->acc >>= 32;
        b->n -= 32;
    }
}

static void flush_bits(bits *b)
{
    while (b->n > 0) {
        if (b->p >= b->end) {
            b->full = 1;
            return;
        }
        *b->p++ = (uint8_t)b->acc;
        b->acc >>= 8;
        b->n -= 8;
    }
    b->n = 0;
}

/* One dynamic Huffman block of items it[0..n-1] (and the end of block),
 * whose symbols' frequencies the parse counted in fl and fd. */
static void write_block(bits *b, const stv__zrows *z, const item *it, int n, int final,
                        uint32_t *fl, uint32_t *fd)
{
    fl[256] = 1;
    /* two distance codes at least, so the code is complete for any inflater */
    if (!fd[0]) fd[0] = 1;
    if (!fd[1]) fd[1] = 1;
    uint8_t ll[NLITLEN + NDIST], cl[NCLEN];
    uint16_t lc[NLITLEN], dc[NDIST], cc[NCLEN];
    code_lengths(fl, NLITLEN, 15, ll);
    code_lengths(fd, NDIST, 15, ll + NLITLEN);
    int hlit = NLITLEN, hdist = NDIST;
    while (hlit > 257 && !ll[hlit - 1]) hlit--;
    while (hdist > 1 && !ll[NLITLEN + hdist - 1]) hdist--;
    /* the code lengths of both, run-length coded (16: repeat, 17/18: zeros) */
    uint8_t seq[NLITLEN + NDIST], rl[NLITLEN + NDIST][2];
    int ns = 0, nr = 0;
    memcpy(seq, ll, (size_t)hlit);
    memcpy(seq + hlit, ll + NLITLEN, (size_t)hdist);
    ns = hlit + hdist;
    uint32_t fc[NCLEN] = {0};
    for (int i = 0; i < ns;) {
        int v = seq[i], k = 1;
        while (i + k < ns && seq[i + k] == v) k++;
        int left = k;
        if (!v) {
            while (left >= 11) {
                int r = left > 138 ? 138 : left;
                rl[nr][0] = 18, rl[nr++][1] = (uint8_t)(r - 11);
                left -= r;
            }
            if (left >= 3) {
                rl[nr][0] = 17, rl[nr++][1] = (uint8_t)(left - 3);
                left = 0;
            }
        } else {
            rl[nr][0] = (uint8_t)v, rl[nr++][1] = 0;
            left--;
            while (left >= 3) {
                int r = left > 6 ? 6 : left;
                rl[nr][0] = 16, rl[nr++][1] = (uint8_t)(r - 3);
                left -= r;
            }
        }
        while (left-- > 0) rl[nr][0] = (uint8_t)v, rl[nr++][1] = 0;
        i += k;
    }
    for (int i = 0; i < nr; i++) fc[rl[i][0]]++;
    code_lengths(fc, NCLEN, 7, cl);
    static const uint8_t order[NCLEN] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                         11, 4,  12, 3, 13, 2, 14, 1, 15};
    int hclen = NCLEN;
    while (hclen > 4 && !cl[order[hclen - 1]]) hclen--;
    canonical(ll, NLITLEN, lc);
    canonical(ll + NLITLEN, NDIST, dc);
    canonical(cl, NCLEN, cc);
    put(b, final ? 1u : 0u, 1);
    put(b, 2, 2);
    put(b, (uint32_t)(hlit - 257), 5);
    put(b, (uint32_t)(hdist - 1), 5);
    put(b, (uint32_t)(hclen - 4), 4);
    for (int i = 0; i < hclen; i++) put(b, cl[order[i]], 3);
    static const uint8_t rl_extra[3] = {2, 3, 7};
    for (int i = 0; i < nr; i++) {
        int s = rl[i][0];
        put(b, cc[s], cl[s]);
        if (s >= 16) put(b, rl[i][1], rl_extra[s - 16]);
    }
    const uint8_t *dl = ll + NLITLEN;
    /* Where the block's worst case (48 bits an item) fits, the items go out
     * through a 64-bit accumulator stored 8 bytes at a time, unchecked;
     * else through put, which checks every word. */
    int i = 0;
    if ((size_t)(b->end - b->p) >= (size_t)n * 6 + 16) {
        uint8_t *p = b->p;
        uint64_t acc = b->acc;
        int nb = b->n;
        store_le64(p, acc); /* fewer than 8 bits left over, so an item fits */
        p += nb >> 3;
        acc >>= nb & ~7;
        nb &= 7;
        for (; i < n; i++) {
            if (!it[i].dist) {
                acc |= (uint64_t)lc[it[i].len] << nb;
                nb += ll[it[i].len];
            } else { /* a code and its extra bits in one: at most 15 + 5, then 15 + 13 bits */
                const uint32_t ls = z->len_sym[it[i].len];
                const int s = (int)(ls & 0xffff), v = it[i].dist - 1, d = dist_sym(z, it[i].dist);
                acc |= (uint64_t)(lc[s] | (ls >> 16 & 0xff) << ll[s]) << nb;
                nb += ll[s] + (int)(ls >> 24);
                acc |= (uint64_t)(dc[d] | (uint32_t)(v - z->dist_base[d]) << dl[d]) << nb;
                nb += dl[d] + z->dist_extra[d];
            }
            store_le64(p, acc);
            p += nb >> 3;
            acc >>= nb & ~7;
            nb &= 7;
        }
        b->p = p;
        b->acc = acc;
        b->n = nb;
    }
    for (; i < n && !b->full; i++) {
        if (!it[i].dist) {
            put(b, lc[it[i].len], ll[it[i].len]);
            continue;
        }
        const uint32_t ls = z->len_sym[it[i].len];
        int s = (int)(ls & 0xffff), ne, ex;
        put(b, lc[s] | (ls >> 16 & 0xff) << ll[s], ll[s] + (int)(ls >> 24));
        dist_code(it[i].dist, &s, &ne, &ex);
        put(b, dc[s] | (uint32_t)ex << dl[s], dl[s] + ne);
    }
    put(b, lc[256], ll[256]);
}

/* The longest match at in + i (up to max bytes) among the distances tried:
 * a run, the row above (more, such as the row above shifted by a pixel,
 * measured larger: long matches at scattered distances cost more in codes
 * than they save), then what the hash of the next 4 bytes last saw (a
 * glyph drawn before); *dist its distance. inner: i >= up (so i >= 1) and
 * max is MAX_MATCH, which the middle of an image is: its checks go. */
static inline __attribute__((always_inline)) int
longest(stv__zrows *z, const uint8_t *in, size_t i, int max, size_t up, int inner, size_t *dist,
        int (*match_len)(const uint8_t *, const uint8_t *, int))
{
    int best = 0;
    size_t bd = 0;
    if (!inner && max < 4) return 0;
    uint32_t here, there;
    memcpy(&here, in + i, 4);
    if ((inner || i >= 1) && in[i] == in[i - 1]) {
        best = match_len(in + i, in + i - 1, max);
        bd = 1;
    }
    if (best < max && (inner || i >= up)) {
        memcpy(&there, in + i - up, 4);
        if (here == there) {
            int l = match_len(in + i, in + i - up, max);
            if (l > best) best = l, bd = up;
        }
    }
    uint32_t h = (here * 2654435761u) >> (32 - HASH_BITS);
    if (best < 4) {
        size_t p = z->head[h];
        if (p && i - (p - 1) <= MAX_DIST) {
            memcpy(&there, in + p - 1, 4);
            if (here == there) {
                int l = match_len(in + i, in + p - 1, max);
                if (l > best) best = l, bd = i - (p - 1);
            }
        }
    }
    z->head[h] = (uint32_t)(i + 1);
    *dist = bd;
    return best;
}

/* The stream; inlined into one function per instruction set, with its
 * match_len. */
static inline __attribute__((always_inline)) size_t
compress(stv__zrows *z, const uint8_t *in, size_t len, size_t stride, uint8_t *out, size_t cap,
         int (*match_len)(const uint8_t *, const uint8_t *, int))
{
    if (cap < 16) return 0;
    bits b = {out, out + cap - 4, 0, 0, 0}; /* 4 bytes kept for the Adler-32 */
    put(&b, 0x78, 8);                       /* zlib: deflate, 32 KiB window, no dictionary */
    put(&b, 0x5e, 8);
    const size_t up = stride <= MAX_DIST ? stride : 1;
    memset(z->head, 0, sizeof z->head);
    size_t i = 0;
    int n = 0;
    uint32_t fl[NLITLEN] = {0}, fd[NDIST] = {0}; /* the block's frequencies, counted as it goes */
    while (i < len) {
        size_t bd;
        int best = i >= up && len - i >= MAX_MATCH
                       ? longest(z, in, i, MAX_MATCH, up, 1, &bd, match_len)
                       : longest(z, in, i, len - i < MAX_MATCH ? (int)(len - i) : MAX_MATCH, up, 0,
                                 &bd, match_len);
        if (best >= MIN_MATCH) {
            z->it[n++] = (item){(uint16_t)best, (uint16_t)bd};
            fl[z->len_sym[best] & 0xffff]++;
            fd[dist_sym(z, (int)bd)]++;
            i += (size_t)best;
        } else {
            z->it[n++] = (item){in[i], 0};
            fl[in[i]]++;
            i++;
        }
        if (n == BLOCK) {
            write_block(&b, z, z->it, n, i >= len, fl, fd);
            n = 0;
            memset(fl, 0, sizeof fl);
            memset(fd, 0, sizeof fd);
            if (b.full) return 0;
        }
    }
    if (n || !len) write_block(&b, z, z->it, n, 1, fl, fd);
    flush_bits(&b);
    if (b.full) return 0;
    uint32_t a = libdeflate_adler32(1, in, len);
    for (int k = 3; k >= 0; k--) *b.p++ = (uint8_t)(a >> (8 * k));
    return (size_t)(b.p - out);
}

static size_t compress_c(stv__zrows *z, const uint8_t *in, size_t len, size_t stride, uint8_t *out,
                         size_t cap)
{
    return compress(z, in, len, stride, out, cap, match_len_c);
}

#if STV__PNG_X86
static size_t compress_sse2(stv__zrows *z, const uint8_t *in, size_t len, size_t stride,
                            uint8_t *out, size_t cap)
{
    return compress(z, in, len, stride, out, cap, match_len_sse2);
}

__attribute__((target("avx2"))) static size_t
compress_avx2(stv__zrows *z, const uint8_t *in, size_t len, size_t stride, uint8_t *out, size_t cap)
{
    return compress(z, in, len, stride, out, cap, match_len_avx2);
}
#endif

size_t stv__zrows_compress(stv__zrows *z, const uint8_t *in, size_t len, size_t stride,
                           uint8_t *out, size_t cap)
{
#if STV__PNG_X86
    int level = stv__png_simd(-1);
    if (level >= STV__SIMD_AVX2) return compress_avx2(z, in, len, stride, out, cap);
    if (level >= STV__SIMD_SSE2) return compress_sse2(z, in, len, stride, out, cap);
#endif
    return compress_c(z, in, len, stride, out, cap);
}
