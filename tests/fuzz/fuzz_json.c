/* fuzz_json.c - libFuzzer entry for the JSON reader. */
#include <gadpp_host/json.h>

#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    gadpp_json *j;
    char err[256];
    if (gadpp_json_parse("fuzz", (const char *)data, size, &j, err, sizeof err) == 0) {
        gadpp_map_point *p;
        int n = gadpp_json_points(j, &p, err, sizeof err);
        if (n >= 0)
            free(p);
        gadpp_json_free(j);
    } else if (strncmp(err, "fuzz:", 5) != 0) {
        abort();
    }
    return 0;
}
