// The clamped target distance field of the registration (binding 0 of registration_match.comp): reads
// at the nearest pixel and bilinear between pixel centres, outside the target pc.outside, as
// DistanceField in registration_cpu.cpp.
layout(std430, set = 0, binding = 0) readonly buffer Field { float field[]; };

float field_nearest(int x, int y)
{
    const bool in_target = x >= 0 && y >= 0 && x < pc.field_width && y < pc.field_height;
    // Always read (a clamped index) and select: no divergent branch around the gather.
    const float v = field[clamp(y, 0, pc.field_height - 1) * pc.field_width + clamp(x, 0, pc.field_width - 1)];
    return in_target ? v : pc.outside;
}

float field_bilinear(vec2 p)
{
    precise float sx = p.x - 0.5, sy = p.y - 0.5;
    const float fx = floor(sx), fy = floor(sy);
    const int x = int(fx), y = int(fy);
    precise float u = sx - fx, v = sy - fy;
    const float a = field_nearest(x, y), b = field_nearest(x + 1, y), c = field_nearest(x, y + 1),
                e = field_nearest(x + 1, y + 1);
    precise float r = (1.0 - v) * ((1.0 - u) * a + u * b) + v * ((1.0 - u) * c + u * e);
    return r;
}
