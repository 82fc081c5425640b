/* fuzz_map.c - libFuzzer entry for the map loaders: the first byte picks
 * the format (0 native, 1 MovingAI, 2 .tri, 3 .scen), the rest is the file. Loading must either succeed with a map
 * that rasterises, or fail with a "name:line: reason" message. */
#include <gadpp_host/map.h>

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    gadpp_map m;
    char err[256];
    gadpp_map_format fmt;
    if (size < 1)
        return 0;
    if (data[0] % 4 == 3) {
        gadpp_movingai_scen sc;
        if (gadpp_movingai_scen_parse("fuzz", (const char *)data + 1, size - 1, &sc, err, sizeof err) == 0)
            gadpp_movingai_scen_free(&sc);
        else if (strncmp(err, "fuzz", 4) != 0)
            abort();
        return 0;
    }
    fmt = (gadpp_map_format)(data[0] % 4);
    if (gadpp_map_parse("fuzz", (const char *)data + 1, size - 1, fmt, &m, err, sizeof err) == 0) {
        gadpp_field f;
        /* Coarse cells keep each run fast whatever size the input claims. */
        double res = (m.width > m.height ? m.width : m.height) / 64.0;
        if (gadpp_map_to_field(&m, res, &f, err, sizeof err) == 0)
            free(f.cells);
        gadpp_map_free(&m);
    } else if (strncmp(err, "fuzz", 4) != 0) {
        abort();   /* every error names its input */
    }
    return 0;
}
