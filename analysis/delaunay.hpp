// The neighbours of points in a periodic plane: the edges of its Delaunay triangulation (Qhull).
//
// The planar bond order needs the spheres' 2D neighbours in a slab. A distance cut-off in
// projection also bonds spheres stacked inside the slab and misses or doubles neighbours at
// densities where the first shell is not sharp; the Delaunay triangulation names each point's
// natural neighbours at any density. The plane is made periodic by triangulating the points with
// their eight surrounding images and keeping the edges that touch the primary cell.
#pragma once

#include <vector>

namespace analysis {

struct PlaneBond {
    int a = 0, b = 0;           // point indices, a <= b
    double du = 0.0, dv = 0.0;  // the separation from a to the image of b it is bonded to
};

// Points (u[k], v[k]) in the plane, periodic in u with period `length` and in v with period
// `length`; an image one period up in v is moved by `shift` along u (the Lees–Edwards offset of
// the x–y plane; 0 for the x–z plane). Returns every Delaunay edge of the periodic plane once, in
// the order of (a, b, du, dv), whatever order Qhull finds them in.
// Only the images within `image_margin` of the primary cell are triangulated (at most half a
// period), and the slab again with all eight when a triangle at a primary point has a circumcircle
// reaching past them: the bonds are those of all images either way (INFINITY: all images at once,
// the brute-force reference). A dense slab's circumcircles are under a diameter across, so 3 d
// cuts the points Qhull sees from 9n to about 2n at N = 4000.
// Throws InputError when Qhull cannot triangulate the points (fewer than three, or all collinear).
std::vector<PlaneBond> periodic_delaunay(const std::vector<double>& u, const std::vector<double>& v, double length,
                                         double shift, double image_margin = 3.0);

// The same for points periodic in u only (v open, as across a channel's walls), or, with length
// = 0, not periodic at all (a camera's window): every Delaunay edge once. An open triangulation's
// edges along the points' hull may join spheres that are no neighbours; the caller counts only
// the bonds of points away from the open edges.
std::vector<PlaneBond> strip_delaunay(const std::vector<double>& u, const std::vector<double>& v, double length,
                                      double image_margin = 3.0);

}  // namespace analysis
