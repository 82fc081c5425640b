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
 * Record, at the start of the page, little-endian words:
 *    0  magic   u32  FW_M4_KEY_MAGIC: the validity marker, programmed last
 *    4  length  u32  key bytes, GADPP_AUTH_KEY_LEN
 *    8  key     32 bytes
 *   40  check   8 bytes: SHA-256 of "gadpp-fw-keypage" || bytes 4..40,
 *               truncated. A hash, not a CRC: a CRC is linear in the key
 *               bits, so it would publish linear relations between them.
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
#define FW_M4_KEY_RECORD 48u        ///< bytes of the record
#define FW_M4_KEY_CHECK 8u          ///< bytes of the check value

/// What fw_m4_keypage_decode found.
typedef enum fw_m4_keypage_status {
    FW_M4_KEYPAGE_NONE = 0,         ///< no marker: erased, or never provisioned
    FW_M4_KEYPAGE_KEY = 1,          ///< a whole record: the key was copied out
    FW_M4_KEYPAGE_CORRUPT = -30     ///< marker present, length or check wrong
} fw_m4_keypage_status;

/// Writes the record for key[0..GADPP_AUTH_KEY_LEN) into
/// rec[0..FW_M4_KEY_RECORD), magic included. The caller programs bytes 4..
/// first and the magic word last, so a torn write reads as NONE.
void fw_m4_keypage_encode(uint8_t rec[FW_M4_KEY_RECORD], const uint8_t key[GADPP_AUTH_KEY_LEN]);

/// Reads a record from rec[0..FW_M4_KEY_RECORD). Returns FW_M4_KEYPAGE_KEY
/// with the key in key[0..GADPP_AUTH_KEY_LEN), FW_M4_KEYPAGE_NONE, or
/// FW_M4_KEYPAGE_CORRUPT (key untouched in both). The caller wipes key.
int fw_m4_keypage_decode(const uint8_t rec[FW_M4_KEY_RECORD], uint8_t key[GADPP_AUTH_KEY_LEN]);

#endif /* FW_M4_KEYPAGE_H */
