// max_deviation, the one rule behind it: a vertex farther than a radius from its origin goes back
// onto the ball, keeping as much of its move along its normal as fits (that part removes noise;
// the tangential part only slides the vertex along the surface): first the tangential part
// shrinks, then the normal part. The pipeline applies it once after the run in the caller's
// units, exactly (core/denoise.cpp: the guarantee); the umbrella, bilateral and vertex-nlm
// methods also apply it after each iteration (a trust region: the next iteration's neighbours
// see the held vertices and adapt to them). bench/deviation_limit.py measures both against a
// plain clamp along the displacement.
#pragma once

#include "core/mesh.hpp"

namespace mdn {

// Moves every vertex of points farther than radius from the same row of origin back onto that
// ball: with n the area-weighted vertex normal of points, the displacement's normal part is
// clamped to radius, its tangential part scaled to fill what is left, then the whole displacement
// shortened bit by bit until the distance, computed in double, is at most radius. A vertex
// without a normal is moved back along its displacement. Rows within radius keep their bits.
// radius <= 0: nothing moves.
void limit_deviation(const Mesh &mesh, const Points &origin, double radius, int threads,
                     Points &points);

} // namespace mdn
