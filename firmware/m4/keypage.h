/*
 * keypage.h - the sensor node's deployment key (gadpp/auth.h) in the
 * board's config flash: the record layout shared by the M4 HAL, which reads
 * it at boot, and gadpp-fw-keypage, which writes a page image from a
 * gadpp-keygen key file on the host.
 *
 * Why config flash and not the image: the image is one build for every
 * deployment; it sits in build folders, CI artefacts and update bundles,
 * and its source is public. A key compiled into it would be in every copy,
 * and changing the key would mean a new build. A key provisioned into a
 * flash page belongs to one deployment, is written once per board from the
 * deployment's key file, and survives firmware updates (which rewrite the
 * image, not this page). On a real part the page also sits behind the
 * flash read-out protection; the image need not.
 *
 * Why its own page, below the config page (FW_M4_CONFIG_ADDR): the config
 * page is erased and reprogrammed on every boot (boot_count), and flash
 * erases whole pages. A key inside it would be rewritten on every boot and
 * lost by a power cut between erase and program, turning a keyed node into
 * an unkeyed one. The key page is written at provisioning only; the
 * firmware never erases it.
 *
 * What it holds: the node's own keys and nothing else (gadpp/kdf.h): K_node
 * of this node and K_cluster of its cluster, with the ids they belong to,
 * so that a board provisioned for another node refuses to boot instead of
 * signing under someone else's identity. Never the master key, never
 * another node's key: a captured board gives away its own messages only.
 *
 * Record, at the start of the page, little-endian words:
 *    0  magic    u32  FW_M4_KEY_MAGIC: the validity marker, programmed last
 *    4  length   u32  FW_M4_KEY_BODY (72) for keys, 0 for "insecure"
 *    8  node id  u32  \
 *   12  cluster  u32   | the body, only when length is 72
 *   16  K_node   32    |
 *   48  K_cluster 32  /
 *  8+length check 8 bytes: SHA-256 of "gadpp-fw-keypage" || bytes
 *               4..8+length, truncated. A hash, not a CRC: a CRC is linear
 *               in the key bits, so it would publish linear relations
 *               between them.
 * The "insecure" record (length 0) is the board's --insecure: written on
 * purpose by gadpp-fw-keypage --insecure, it lets the node run without
 * keys, and the node says so at boot. An erased page (no marker) is not
 * that: the node refuses to run, as gadpp-node refuses without a key file.
 * The rest of the page stays erased (0xFF).
 *
 * Portable C99 (core rules: no heap, no I/O). Reentrant.
 */
#ifndef FW_M4_KEYPAGE_H
#define FW_M4_KEYPAGE_H

#include <stdint.h>
#include <gadpp/auth.h>

/// The page just below the config page (hal_m4.h), 4 KiB.
#define FW_M4_KEY_ADDR 0x003FE000u
#define FW_M4_KEY_PAGE 4096u

#define FW_M4_KEY_MAGIC 0x59454B46u ///< "FKEY" in memory
#define FW_M4_KEY_BODY (8u + 2u * GADPP_AUTH_KEY_LEN)
#define FW_M4_KEY_CHECK 8u          ///< bytes of the check value
#define FW_M4_KEY_RECORD (8u + FW_M4_KEY_BODY + FW_M4_KEY_CHECK)   ///< 88: the longest record

/// A node's keys as the page holds them.
typedef struct fw_m4_keys {
    uint32_t node_id, cluster;
    uint8_t node[GADPP_AUTH_KEY_LEN];       ///< K_node(node_id)
    uint8_t cluster_key[GADPP_AUTH_KEY_LEN];///< K_cluster(cluster)
} fw_m4_keys;

/// What fw_m4_keypage_decode found.
typedef enum fw_m4_keypage_status {
    FW_M4_KEYPAGE_NONE = 0,         ///< no marker: erased, or never provisioned
    FW_M4_KEYPAGE_KEY = 1,          ///< a whole key record: the keys were copied out
    FW_M4_KEYPAGE_INSECURE = 2,     ///< a whole "insecure" record
    FW_M4_KEYPAGE_CORRUPT = -30     ///< marker present, length or check wrong
} fw_m4_keypage_status;

/// Writes the key record for *k into rec[0..FW_M4_KEY_RECORD), magic
/// included, or with k NULL the insecure record (its first 16 bytes; the
/// rest of rec is left alone). The caller programs bytes 4.. first and the
/// magic word last, so a torn write reads as NONE.
void fw_m4_keypage_encode(uint8_t rec[FW_M4_KEY_RECORD], const fw_m4_keys *k);

/// Reads a record from rec[0..FW_M4_KEY_RECORD). Returns FW_M4_KEYPAGE_KEY
/// with the keys in *k, FW_M4_KEYPAGE_INSECURE, FW_M4_KEYPAGE_NONE, or
/// FW_M4_KEYPAGE_CORRUPT (*k untouched but for KEY). The caller wipes *k.
int fw_m4_keypage_decode(const uint8_t rec[FW_M4_KEY_RECORD], fw_m4_keys *k);

#endif /* FW_M4_KEYPAGE_H */
