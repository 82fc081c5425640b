/* fuzz_pgm.c - libFuzzer entry for the PGM decoder of ROS map_server maps
 * (host/src/map_ros.c): any input either decodes to w x h pixels within
 * maxval, or fails with a "fuzz:line: reason" message. */
#include "../src/map_ros.h"

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    gadpp_host_pgm img;
    char err[256];
    if (gadpp_host_pgm_parse("fuzz", data, size, &img, err, sizeof err) == 0) {
        size_t i, n = (size_t)img.w * (size_t)img.h;
        if (img.w < 1 || img.h < 1 || img.maxval < 1 || img.maxval > 255)
            abort();
        for (i = 0; i < n; i++)
            if (img.px[i] > img.maxval)
                abort();
        free(img.px);
    } else if (strncmp(err, "fuzz:", 5) != 0) {
        abort();   /* every error names its input and line */
    }
    return 0;
}
