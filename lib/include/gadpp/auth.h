/*
 * auth.h - message authentication: HMAC-SHA256 (RFC 2104, FIPS 180-4)
 * truncated to 128 bits, over an encoded LCM message of msgs/gadpp.lcm.
 *
 * Why a MAC and not only seq checks: the receivers already drop replays
 * by (sender, boot_id, seq), but anyone on the network can forge a fresh
 * header. With a per-deployment key shared by the cluster heads, the base
 * station and the robot, a forged or altered alert or path fails
 * verification; a replayed one still carries its old seq, which the MAC
 * binds, so the seq check catches it.
 *
 * Where the MAC lies. Every message of gadpp.lcm has header_t as its first
 * member, and LCM encodes a top-level message as its 8-byte type hash
 * followed by the members in order, big-endian, with no padding and no hash
 * for nested structs. So the header's fields come first at fixed offsets:
 *
 *   0  type hash  int64     8
 *   8  version    int16     2
 *  10  sender     int32     4
 *  14  seq        int64     8
 *  22  utime      int64     8
 *  30  boot_id    int64     8
 *  38  mac        byte[16] 16   -> GADPP_AUTH_MAC_OFFSET
 *  54  the message's own members
 *
 * The MAC is computed over the whole encoded message with mac[0..16) taken
 * as zero, so a sender encodes with mac zeroed, signs in place, and sends;
 * a receiver verifies the bytes exactly as received, before decoding. A
 * change to header_t in gadpp.lcm moves the offset: test_auth checks it
 * against the generated encoder.
 *
 * Portable C99, no heap, no I/O; every state is a plain struct of the
 * caller's. Reentrant: functions touch only their arguments. A key object
 * holds the HMAC's inner and outer states after the key block, so each MAC
 * costs the message's blocks plus two, not four more.
 */
#ifndef GADPP_AUTH_H
#define GADPP_AUTH_H

#include <stddef.h>
#include <stdint.h>
#include <gadpp/error.h>   /* GADPP_ERR_AUTH, returned by gadpp_auth_verify */

#ifdef __cplusplus
extern "C" {
#endif

#define GADPP_SHA256_LEN 32         ///< digest bytes
#define GADPP_SHA256_BLOCK 64       ///< block bytes
#define GADPP_AUTH_MAC_LEN 16       ///< the header's mac[16]: HMAC-SHA256 truncated (RFC 2104 sec. 5)
#define GADPP_AUTH_MAC_OFFSET 38    ///< see the table above
/// The shortest buffer that holds a type hash and a whole header.
#define GADPP_AUTH_MIN_MSG (GADPP_AUTH_MAC_OFFSET + GADPP_AUTH_MAC_LEN)
/// Deployment keys are this long (gadpp-keygen writes 32 random bytes);
/// the HMAC itself takes a key of any length.
#define GADPP_AUTH_KEY_LEN 32

/// A running SHA-256. Zero-initialisation is not valid: use gadpp_sha256_init.
typedef struct gadpp_sha256 {
    uint32_t h[8];
    uint64_t bytes;                 ///< message bytes so far
    uint8_t block[GADPP_SHA256_BLOCK];
    uint32_t fill;                  ///< bytes waiting in block
} gadpp_sha256;

/// A prepared HMAC key: the hash states after the padded key block.
typedef struct gadpp_auth_key {
    gadpp_sha256 inner, outer;
    int ready;                      ///< 1 after gadpp_auth_key_init succeeded
} gadpp_auth_key;

/// Starts a SHA-256. Never fails.
void gadpp_sha256_init(gadpp_sha256 *s);
/// Adds len bytes (data may be NULL when len is 0).
void gadpp_sha256_update(gadpp_sha256 *s, const void *data, size_t len);
/// Writes the 32-byte digest to out; *s is spent afterwards.
void gadpp_sha256_final(gadpp_sha256 *s, uint8_t out[GADPP_SHA256_LEN]);

/// Prepares *k from key[0..len). Any length >= 1 (longer than a block is
/// hashed first, as RFC 2104 says). Returns 0, or GADPP_ERR_INVAL for a
/// NULL pointer or an empty key. The caller may wipe key afterwards; *k
/// holds key-derived secrets and should be wiped (memset) when done.
int gadpp_auth_key_init(gadpp_auth_key *k, const uint8_t *key, size_t len);

/// Full HMAC-SHA256 of msg[0..len) under *k into out (32 bytes).
/// Returns 0, or GADPP_ERR_INVAL (key not ready, NULL msg with len > 0).
int gadpp_hmac_sha256(const gadpp_auth_key *k, const void *msg, size_t len,
                      uint8_t out[GADPP_SHA256_LEN]);

/// The 16-byte MAC of an encoded message msg[0..len), its mac field taken
/// as zero whatever it holds. Returns 0, or GADPP_ERR_INVAL (key not
/// ready, len < GADPP_AUTH_MIN_MSG).
int gadpp_auth_mac(const gadpp_auth_key *k, const uint8_t *msg, size_t len,
                   uint8_t mac[GADPP_AUTH_MAC_LEN]);

/// Signs an encoded message in place: writes its MAC into
/// msg[GADPP_AUTH_MAC_OFFSET..+16). Returns 0 or GADPP_ERR_INVAL as above.
int gadpp_auth_sign(const gadpp_auth_key *k, uint8_t *msg, size_t len);

/// Checks the MAC of an encoded message as received. The comparison takes
/// the same time whichever bytes differ, so timing tells an attacker
/// nothing about a forged MAC's prefix. Returns 0 when it matches,
/// GADPP_ERR_AUTH when it does not, GADPP_ERR_INVAL as above (a message too
/// short to hold a header cannot be authentic either).
int gadpp_auth_verify(const gadpp_auth_key *k, const uint8_t *msg, size_t len);

/// Constant-time comparison of a[0..n) and b[0..n): 1 when equal, else 0.
int gadpp_auth_equal(const uint8_t *a, const uint8_t *b, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_AUTH_H */
