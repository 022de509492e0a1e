// png_check FILE WIDTH HEIGHT: exits 0 when FILE is a PNG of that size that is not uniform
// (some pixels differ by more than 8 levels). Used by the viewer screenshot test.
#include <stb_image.h>

#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: png_check FILE WIDTH HEIGHT\n");
        return 2;
    }
    int w = 0, h = 0, n = 0;
    unsigned char* p = stbi_load(argv[1], &w, &h, &n, 3);
    if (!p) {
        std::fprintf(stderr, "FAIL: %s: cannot read PNG\n", argv[1]);
        return 1;
    }
    int ew = std::atoi(argv[2]), eh = std::atoi(argv[3]);
    int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
    for (long i = 0; i < static_cast<long>(w) * h; ++i)
        for (int c = 0; c < 3; ++c) {
            int v = p[3 * i + c];
            lo[c] = v < lo[c] ? v : lo[c];
            hi[c] = v > hi[c] ? v : hi[c];
        }
    stbi_image_free(p);
    int range = 0;
    for (int c = 0; c < 3; ++c) range = hi[c] - lo[c] > range ? hi[c] - lo[c] : range;
    std::printf("%s: %dx%d, value range %d\n", argv[1], w, h, range);
    if (w != ew || h != eh) {
        std::fprintf(stderr, "FAIL: expected %dx%d\n", ew, eh);
        return 1;
    }
    if (range <= 8) {
        std::fprintf(stderr, "FAIL: the image is uniform\n");
        return 1;
    }
    return 0;
}
