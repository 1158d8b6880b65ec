// Blurs a unit impulse with the installed celkit: the result must keep the impulse's mass and be
// symmetric about it (an independent check, not celkit's own numbers). Exits 0 when it does.
#include <celkit/ops/gaussian_blur.hpp>

#include <cmath>
#include <cstdio>

int main()
{
    celkit::ImageF image(33, 21, 1, 0.0f);
    image.at(16, 10) = 1.0f;
    const celkit::ImageF blurred = celkit::ops::gaussian_blur_cpu(image, {2.0f});
    double sum = 0.0, asymmetry = 0.0;
    for (int y = 0; y < 21; ++y)
        for (int x = 0; x < 33; ++x) {
            sum += blurred.at(x, y);
            asymmetry = std::fmax(asymmetry, std::fabs(blurred.at(x, y) - blurred.at(32 - x, 20 - y)));
        }
    std::printf("consumer: mass %.6f, asymmetry %.2e, centre %.5f\n", sum, asymmetry, blurred.at(16, 10));
    const double centre = 1.0 / (2.0 * 3.14159265358979 * 4.0);  // continuous Gaussian peak, sigma 2
    const bool ok = std::fabs(sum - 1.0) < 1e-5 && asymmetry < 1e-7 && std::fabs(blurred.at(16, 10) - centre) < 2e-3;
    return ok ? 0 : 1;
}
