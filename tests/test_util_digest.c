/* test_util_digest.c: SHA-256 against the FIPS 180-2 example vectors. */
#include "check.h"
#include "stv/digest.h"

static int hex_of_is(const char *msg, size_t n, const char *want)
{
    char hex[STV_SHA256_HEX_SIZE];
    stv_sha256_hex(msg, n, hex);
    if (strcmp(hex, want) != 0) fprintf(stderr, "  got %s\n want %s\n", hex, want);
    return strcmp(hex, want) == 0;
}

static void sha256_of_abc_should_match_fips_180_2(void)
{
    CHECK(hex_of_is("abc", 3, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
}

static void sha256_of_the_empty_string_should_match_the_known_digest(void)
{
    CHECK(hex_of_is("", 0, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"));
    CHECK(hex_of_is(NULL, 0, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"));
}

static void sha256_of_the_448_bit_message_should_match_fips_180_2(void)
{
    const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    CHECK(strlen(m) * 8 == 448);
    CHECK(hex_of_is(m, strlen(m),
                    "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"));
}

static void sha256_of_a_million_a_should_match_fips_180_2(void)
{
    size_t n = 1000000;
    char *m = malloc(n);
    CHECK(m != NULL);
    if (!m) return;
    memset(m, 'a', n);
    CHECK(hex_of_is(m, n, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"));
    free(m);
}

static void feeding_in_odd_chunks_should_give_the_one_shot_digest(void)
{
    unsigned char msg[1000], one[32], many[32];
    for (size_t i = 0; i < sizeof msg; i++) msg[i] = (unsigned char)(i * 7 + 3);
    stv_sha256(msg, sizeof msg, one);
    stv_sha256_ctx c;
    stv_sha256_init(&c);
    for (size_t at = 0, step = 1; at < sizeof msg; at += step, step = step * 3 % 71 + 1)
        stv_sha256_update(&c, msg + at, at + step <= sizeof msg ? step : sizeof msg - at);
    stv_sha256_final(&c, many);
    CHECK(memcmp(one, many, 32) == 0);
}

int main(void)
{
    RUN(sha256_of_abc_should_match_fips_180_2);
    RUN(sha256_of_the_empty_string_should_match_the_known_digest);
    RUN(sha256_of_the_448_bit_message_should_match_fips_180_2);
    RUN(sha256_of_a_million_a_should_match_fips_180_2);
    RUN(feeding_in_odd_chunks_should_give_the_one_shot_digest);
    return check_finish();
}
