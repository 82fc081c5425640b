/*
 * frame.c - UART framing with CRC-16 (see frame.h).
 */
#include <fw/frame.h>
#include <gadpp/error.h>
#include "fw_util.h"

enum { ST_HUNT, ST_TAG, ST_LEN0, ST_LEN1, ST_PAYLOAD, ST_CRC0, ST_CRC1 };

uint16_t fw_crc16(uint16_t crc, const uint8_t *buf, size_t len)
{
    size_t i;
    int b;
    for (i = 0; i < len; i++) {
        crc ^= (uint16_t)(buf[i] << 8);
        for (b = 0; b < 8; b++)
            crc = (uint16_t)((crc & 0x8000u) ? ((unsigned)crc << 1) ^ 0x1021u : (unsigned)crc << 1);
    }
    return crc;
}

int fw_frame_encode(uint8_t *out, size_t cap, uint8_t tag, const uint8_t *payload, size_t len)
{
    uint16_t crc;
    if (len > FW_RADIO_MTU || cap < len + FW_FRAME_OVERHEAD)
        return GADPP_ERR_NOSPC;
    out[0] = FW_FRAME_SOF;
    out[1] = tag;
    out[2] = (uint8_t)(len & 0xff);
    out[3] = (uint8_t)(len >> 8);
    if (len)
        fw_memcpy(out + 4, payload, len);
    crc = fw_crc16(0xFFFF, out + 1, len + 3);
    out[4 + len] = (uint8_t)(crc & 0xff);
    out[5 + len] = (uint8_t)(crc >> 8);
    return (int)(len + FW_FRAME_OVERHEAD);
}

void fw_frame_reset(fw_frame_decoder *d)
{
    fw_memset(d, 0, sizeof *d);
}

int fw_frame_feed(fw_frame_decoder *d, uint8_t byte)
{
    uint8_t hdr[3];
    switch (d->state) {
    case ST_HUNT:
        if (byte == FW_FRAME_SOF)
            d->state = ST_TAG;
        else
            d->junk_bytes++;
        return 0;
    case ST_TAG:
        d->tag = byte;
        d->state = ST_LEN0;
        return 0;
    case ST_LEN0:
        d->len = byte;
        d->state = ST_LEN1;
        return 0;
    case ST_LEN1:
        d->len = (uint16_t)(d->len | (byte << 8));
        if (d->len > FW_RADIO_MTU) {
            d->oversize++;
            d->state = ST_HUNT;
            return 0;
        }
        d->pos = 0;
        d->state = d->len ? ST_PAYLOAD : ST_CRC0;
        return 0;
    case ST_PAYLOAD:
        d->buf[d->pos++] = byte;
        if (d->pos == d->len)
            d->state = ST_CRC0;
        return 0;
    case ST_CRC0:
        d->crc_rx = byte;
        d->state = ST_CRC1;
        return 0;
    default:
        d->crc_rx = (uint16_t)(d->crc_rx | (byte << 8));
        d->state = ST_HUNT;
        hdr[0] = d->tag;
        hdr[1] = (uint8_t)(d->len & 0xff);
        hdr[2] = (uint8_t)(d->len >> 8);
        if (fw_crc16(fw_crc16(0xFFFF, hdr, 3), d->buf, d->len) != d->crc_rx) {
            d->crc_errors++;
            return 0;
        }
        d->frames++;
        return 1;
    }
}
