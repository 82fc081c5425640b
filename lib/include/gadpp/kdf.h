/*
 * kdf.h - HKDF-SHA256 (RFC 5869) and the deployment's key hierarchy: every
 * key a process holds is derived from one master key that only the base
 * station keeps.
 *
 * Why a hierarchy and not one deployment key: sensor nodes sit in the field
 * where anyone can pick one up and read its flash. With one key for every
 * message, a captured node could sign paths and drive the robot anywhere,
 * or forge alerts for every cluster. So each link gets its own key, and a
 * process holds only the keys of the links it is an end of:
 *
 *   key          info (HKDF-Expand)          held by              signs
 *   master       -                           base station (and    nothing on the air
 *                                            the run recorder)
 *   K_path       "gadpp path"                base station, robot  path_t, tracks_t,
 *                                                                 robot_state_t
 *   K_node(i)    "gadpp node" || be32(i)     node i, base station node i's alert_t
 *   K_cluster(c) "gadpp cluster" || be32(c)  nodes of cluster c,  report_t, heartbeat_t
 *                                            base station         of cluster c
 *
 * The base station derives any K_node / K_cluster on demand from the
 * master; a node's key file (and the M4 key page) carries K_node of that
 * node and K_cluster of its cluster, nothing else.
 *
 * Why a cluster key for the node-to-node traffic, and not pairwise keys.
 * Reports and heartbeats are broadcasts to every member of the cluster
 * (every member runs the tracker, so that a new head continues from the
 * same tracks). Per-sender authenticity of a broadcast under symmetric
 * keys needs one MAC per receiver (pairwise keys) or delayed key
 * disclosure (TESLA); the header has room for one MAC. And it would not
 * take power from a captured member: with its own messages alone it can
 * already report any detection and claim the head with any term, so its
 * cluster's view is its to poison whatever the scheme. What matters is
 * where that ends, and the hierarchy puts the boundary there: a captured
 * node cannot sign a path (no K_path), cannot sign another node's alert (no
 * K_node(j)), and cannot reach another cluster (no K_cluster(d); the base
 * station also takes alerts from node i only for i's own cluster). A
 * captured head is the same case: its alerts are its own and stay in its
 * cluster. SECURITY.md has the whole threat model.
 *
 * Salt: a fixed, public string ("gadpp-kdf-v1"), as RFC 5869 sec. 3.1
 * allows when no secret salt exists: it separates these keys from any other
 * use of the same master.
 *
 * Key epochs (keysched.h). A rotation replaces every key: the role keys of
 * epoch e are derived, by the table above, from the master of epoch e, and
 * each epoch's master is fresh random bytes (gadpp-keygen --rotate), not
 * derived from the one before. A rotation exists to replace keys that may
 * have leaked; a next master computable from the old one (a ratchet such
 * as HKDF(master_e, "next")) would leak with it, and one computable from
 * a role key would let a captured node follow every rotation. With
 * independent masters, a node captured in epoch e opens nothing of epoch
 * e + 1 unless it is given that epoch's file, which is exactly what a
 * rotation withholds from a node known or feared to be captured. The
 * derivation itself is unchanged (same salt and info for every epoch):
 * distinct masters already give distinct keys, and epoch 1's keys stay
 * those of the files written before epochs existed.
 *
 * Portable C99, no heap, no I/O. Reentrant.
 */
#ifndef GADPP_KDF_H
#define GADPP_KDF_H

#include <stddef.h>
#include <stdint.h>
#include <gadpp/auth.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Longest output of one HKDF-Expand (RFC 5869: 255 hash lengths).
#define GADPP_HKDF_MAX_OUT (255 * GADPP_SHA256_LEN)

/// HKDF-Extract: prk = HMAC-SHA256(salt, ikm). An empty salt (NULL, 0)
/// stands for a block of zeros, as the RFC says. Returns 0, or
/// GADPP_ERR_INVAL (NULL ikm with ikm_len > 0, NULL prk).
int gadpp_hkdf_extract(const uint8_t *salt, size_t salt_len, const uint8_t *ikm, size_t ikm_len,
                       uint8_t prk[GADPP_SHA256_LEN]);

/// HKDF-Expand: out[0..out_len) = T(1) || T(2) || ... under prk. Returns 0,
/// or GADPP_ERR_INVAL (out_len 0 or above GADPP_HKDF_MAX_OUT, NULL
/// pointers, prk_len 0).
int gadpp_hkdf_expand(const uint8_t *prk, size_t prk_len, const uint8_t *info, size_t info_len,
                      uint8_t *out, size_t out_len);

/// Extract then Expand. Returns 0 or GADPP_ERR_INVAL as above.
int gadpp_hkdf(const uint8_t *salt, size_t salt_len, const uint8_t *ikm, size_t ikm_len,
               const uint8_t *info, size_t info_len, uint8_t *out, size_t out_len);

/// The roles of the table above.
typedef enum gadpp_key_kind {
    GADPP_KEY_MASTER = 1,
    GADPP_KEY_PATH = 2,
    GADPP_KEY_NODE = 3,     ///< id: the node id, 1..999
    GADPP_KEY_CLUSTER = 4   ///< id: the cluster id, >= 0
} gadpp_key_kind;

/// Derives the key of `kind` (PATH, NODE, CLUSTER) and `id` (ignored for
/// PATH) from master[0..GADPP_AUTH_KEY_LEN) into out. Returns 0, or
/// GADPP_ERR_INVAL (NULL pointers, kind MASTER or unknown, negative id).
/// The caller wipes out when done.
int gadpp_kdf_derive(const uint8_t master[GADPP_AUTH_KEY_LEN], gadpp_key_kind kind, int32_t id,
                     uint8_t out[GADPP_AUTH_KEY_LEN]);

/// Overwrites p[0..n) with zeros in a way the compiler keeps (a plain
/// memset of a buffer about to die may be removed).
void gadpp_wipe(void *p, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* GADPP_KDF_H */
