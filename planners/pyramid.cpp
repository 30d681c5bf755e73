#include "planners/pyramid.hpp"

#include <algorithm>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

// Geometry of the separation tests (all planes pass through the origin).
//
// A pixel with left boundary column c and depth d (the first obstacle it
// reports) hides the region H = {u >= c, z >= d} (u = fx x / z + cx), which
// lies in the half-space x >= a_c z, a_c = (c - cx) / fx. The pyramid lies
// in x <= a_R z. Two planes separate them:
//  - the pyramid's face: every q in H has distance
//      z_q (a_q - a_R) / sqrt(1 + a_R^2) >= d (a_c - a_R) / sqrt(1 + a_R^2);
//  - the obstacle's edge plane x = a_c z: every pyramid point p with
//    z_p >= min_check_distance m has distance
//      z_p (a_c - a_p) / sqrt(1 + a_c^2) >= m (a_c - a_R) / sqrt(1 + a_c^2).
// The pixel is cleared if either is >= radius ("d-term", "m-term"), or if
// d >= base + radius. The same holds mirrored for the left face and, with
// fy/cy and rows, for the top and bottom faces. Shrinking the rectangle
// keeps every cleared pixel cleared: the m-term grows as the face moves
// inward; for the d-term, sqrt(1 + a_R^2) is replaced by its maximum over
// every position the face can still take (between the sample point and its
// current position), which makes it monotone too.
//
// Choosing the faces: each obstacle pixel not cleared by the expanded
// rectangle's faces names, for each face that can clear it, the outermost
// position that does (monotone, as above). A pixel with one usable face moves
// that face's bound; a pixel with a lateral and a vertical option becomes a
// pair "R <= a or T >= b" in a staircase, and choose_rect then takes the
// largest-area rectangle within the bounds that meets every pair (exact over
// the recorded positions), instead of deciding pixel by pixel.
//
// Why the pyramid is clear: every pixel of the expanded rectangle is at least
// base + radius deep, so everything it shows or hides is at least radius
// behind the base plane; every other pixel nearer than that is cleared by a
// face as above (pixels beyond the "bands" are cleared by the m-term whatever
// their depth, the rest are scanned); the final rectangle lies inside the
// expanded one, inside the usable image area.

namespace rappids {

namespace {
inline double hyp(double a) { return std::sqrt(1.0 + a * a); }
}  // namespace

Pyramid Pyramid::from_bounds(int left, int top, int right, int bottom, double depth,
                             const PinholeIntrinsics& K) {
  if (!(left < right) || !(top < bottom) || !(depth > 0.0))
    throw std::invalid_argument("Pyramid::from_bounds: invalid bounds [" + std::to_string(left) +
                                "," + std::to_string(right) + "]x[" + std::to_string(top) + "," +
                                std::to_string(bottom) + "] depth " + check::number(depth));
  Pyramid p;
  p.left = left;
  p.top = top;
  p.right = right;
  p.bottom = bottom;
  p.depth = depth;
  const double aR = (right - K.cx) / K.fx, aL = (left - K.cx) / K.fx;
  const double bT = (top - K.cy) / K.fy, bB = (bottom - K.cy) / K.fy;
  p.normals[0] = Eigen::Vector3d(-1.0, 0.0, aR) / hyp(aR);  // inside: x <= aR z
  p.normals[1] = Eigen::Vector3d(0.0, 1.0, -bT) / hyp(bT);  // inside: y >= bT z
  p.normals[2] = Eigen::Vector3d(1.0, 0.0, -aL) / hyp(aL);  // inside: x >= aL z
  p.normals[3] = Eigen::Vector3d(0.0, -1.0, bB) / hyp(bB);  // inside: y <= bB z
  p.volume = (aR - aL) * (bB - bT) * depth * depth * depth / 3.0;
  return p;
}

PyramidInflater::PyramidInflater(const InflationParams& params) : p_(params) {}

void PyramidInflater::reset(const DepthImage& depth, const PinholeIntrinsics& K) {
  K.validate();
  if (depth.width != K.width || depth.height != K.height ||
      depth.mm.size() != static_cast<std::size_t>(K.width) * K.height)
    throw std::invalid_argument("PyramidInflater::reset: depth image " +
                                std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                                " does not match intrinsics " + std::to_string(K.width) + "x" +
                                std::to_string(K.height));
  const double ax0 = std::abs((0 - K.cx) / K.fx), ax1 = std::abs((K.width - K.cx) / K.fx);
  const double ay0 = std::abs((0 - K.cy) / K.fy), ay1 = std::abs((K.height - K.cy) / K.fy);
  if (!(ax0 * ax1 < 1.0) || !(ay0 * ay1 < 1.0))
    throw std::invalid_argument(
        "PyramidInflater::reset: field of view too wide (tan of the half angles multiply to >= 1)");
  K_ = K;
  img_ = depth.mm.data();
  w_ = K.width;
  h_ = K.height;
  bw_ = (w_ + kBlock - 1) / kBlock;
  bh_ = (h_ + kBlock - 1) / kBlock;
  bias_ = p_.no_return == NoReturnPolicy::kFreeToMaxRange ? 1 : 0;
  max_range_mm_ = static_cast<int>(std::floor(K.max_range * 1000.0));
  const int ex = static_cast<int>(std::ceil(K.fx * p_.fov_clearance / p_.min_check_distance));
  const int ey = static_cast<int>(std::ceil(K.fy * p_.fov_clearance / p_.min_check_distance));
  al_ = ex;
  ar_ = w_ - ex;
  at_ = ey;
  ab_ = h_ - ey;
  blocks_.resize(static_cast<std::size_t>(bw_) * bh_);
  sw_ = (bw_ + kSuper - 1) / kSuper;
  sh_ = (bh_ + kSuper - 1) / kSuper;
  supers_.resize(static_cast<std::size_t>(sw_) * sh_);
  sqx_.resize(w_ + 1);
  sqy_.resize(h_ + 1);
  for (int c = 0; c <= w_; ++c) sqx_[c] = hyp(ax(c));
  for (int y = 0; y <= h_; ++y) sqy_[y] = hyp(ay(y));
  ax_.resize(w_ + 1);
  ay_.resize(h_ + 1);
  mx_.resize(w_ + 1);
  my_.resize(h_ + 1);
  for (int c = 0; c <= w_; ++c) {
    ax_[c] = ax(c);
    mx_[c] = p_.radius * sqx_[c] / p_.min_check_distance;
  }
  for (int y = 0; y <= h_; ++y) {
    ay_[y] = ay(y);
    my_[y] = p_.radius * sqy_[y] / p_.min_check_distance;
  }
  dirty_.resize(std::max(bw_, bh_) + 1);
  line_min_.assign(std::max(w_, h_), INT_MAX);
  // Each region is scanned away from the rectangle; the face positions a
  // pixel needs are monotone in its distance from the rectangle and its
  // depth when radius <= min_check_distance (the m-term's slope), which
  // lets a line's later pixels that are no nearer be skipped.
  dominance_ = p_.radius <= p_.min_check_distance;
  for (auto* st : {&st_tr_, &st_tl_, &st_br_, &st_bl_}) st->assign(h_ + 1, 0);
  for (auto* cand : {&cand_t_, &cand_b_, &cand_tr_, &cand_tl_, &cand_br_, &cand_bl_}) cand->reserve(h_ + 1);
  colmin_.resize(w_);
  blocks_valid_ = false;
  counts_ = PlanCostCounts{};
}

void PyramidInflater::build_blocks() {
  // Unsigned 16-bit minima via signed ones (x ^ 0x8000 maps unsigned order
  // to signed order), which SSE2 vectorises.
  const std::uint16_t bias = bias_;
  std::int16_t* cm = colmin_.data();
  auto key = [bias](std::uint16_t v) {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(static_cast<std::uint16_t>(v - bias) ^ 0x8000u));
  };
  for (int by = 0; by < bh_; ++by) {
    const int y0 = by * kBlock, y1 = std::min(h_, y0 + kBlock);
    const std::uint16_t* row = img_ + static_cast<std::size_t>(y0) * w_;
    for (int c = 0; c < w_; ++c) cm[c] = key(row[c]);
    for (int y = y0 + 1; y < y1; ++y) {
      row = img_ + static_cast<std::size_t>(y) * w_;
      for (int c = 0; c < w_; ++c) cm[c] = std::min(cm[c], key(row[c]));
    }
    for (int bx = 0; bx < bw_; ++bx) {
      const int c0 = bx * kBlock, c1 = std::min(w_, c0 + kBlock);
      std::int16_t m = cm[c0];
      for (int c = c0 + 1; c < c1; ++c) m = std::min(m, cm[c]);
      blocks_[static_cast<std::size_t>(by) * bw_ + bx] =
          static_cast<std::uint16_t>(static_cast<std::uint16_t>(m) ^ 0x8000u);
    }
  }
  std::fill(supers_.begin(), supers_.end(), 0xFFFF);
  for (int by = 0; by < bh_; ++by)
    for (int bx = 0; bx < bw_; ++bx) {
      std::uint16_t& sm = supers_[static_cast<std::size_t>(by / kSuper) * sw_ + bx / kSuper];
      sm = std::min(sm, blocks_[static_cast<std::size_t>(by) * bw_ + bx]);
    }
  blocks_valid_ = true;
  counts_[CostKind::kBlockPixel] += static_cast<std::uint64_t>(w_) * static_cast<std::uint64_t>(h_);
}

// ---- expansion --------------------------------------------------------------
// Each turn moves an edge to the next block boundary. Blocks whose minimum is
// at least the current nearest depth cannot change anything and are skipped;
// the others are read pixel by pixel.

template <PyramidInflater::Edge E>
bool PyramidInflater::grow(Rect& e, int dreq, int& dexp) {
  // The edge is a column (right, left) or a row (top, bottom); it moves by
  // +1 (right, bottom) or -1 (left, top) line per step, across the span
  // [lo, hi) of the other axis.
  constexpr bool kColumn = E == Edge::kRight || E == Edge::kLeft;
  constexpr bool kForward = E == Edge::kRight || E == Edge::kBottom;
  int& pos = E == Edge::kRight ? e.r : E == Edge::kLeft ? e.l : E == Edge::kTop ? e.t : e.b;
  const int limit = E == Edge::kRight ? ar_ : E == Edge::kLeft ? al_ : E == Edge::kTop ? at_ : ab_;
  const int lo = kColumn ? e.t : e.l, hi = kColumn ? e.b : e.r;
  if (kForward ? pos >= limit : pos <= limit) return false;
  const int first = kForward ? pos : pos - 1;  // the first line outside
  const int target = kForward ? std::min((pos / kBlock + 1) * kBlock, limit)
                              : std::max(((pos - 1) / kBlock) * kBlock, limit);
  const int line_block = first / kBlock;
  int nd = 0;
  for (int k = lo / kBlock; k <= (hi - 1) / kBlock; ++k)
    if ((kColumn ? blk(line_block, k) : blk(k, line_block)) < dexp) dirty_[nd++] = k;
  if (nd == 0) {
    pos = target;
    return true;
  }
  for (int line = first; kForward ? line < target : line >= target; line += kForward ? 1 : -1) {
    int m = 0xFFFF;
    for (int i = 0; i < nd; ++i) {
      const int s0 = std::max(lo, dirty_[i] * kBlock), s1 = std::min(hi, dirty_[i] * kBlock + kBlock);
      counts_[CostKind::kGrowPixel] += static_cast<std::uint64_t>(s1 - s0);
      for (int s = s0; s < s1; ++s) m = std::min(m, kColumn ? pix(line, s) : pix(s, line));
    }
    if (m < dreq) return false;
    dexp = std::min(dexp, m);
    pos = kForward ? line + 1 : line;
  }
  return true;
}

// A pixel nearer than dreq needs a face at least f r / d > f r / dreq pixels
// from it (d-term and m-term alike, as m < dreq), on the far side of the
// point by pixel_buffer: if one lies within that reach of the point both
// horizontally and vertically, no face can clear it and inflation must fail.
bool PyramidInflater::window_clear(double u, double v, int dreq_mm) {
  const double dreq = dreq_mm * 1e-3, buf = p_.pixel_buffer;
  const double wx = buf + K_.fx * p_.radius / dreq, wy = buf + K_.fy * p_.radius / dreq;
  // Pixels whose nearest edge is within the reach: columns c with
  // c < u + wx and c + 1 > u - wx.
  const int c0 = std::max(0, static_cast<int>(std::floor(u - wx))), c1 = std::min(w_, static_cast<int>(std::ceil(u + wx)));
  const int r0 = std::max(0, static_cast<int>(std::floor(v - wy))), r1 = std::min(h_, static_cast<int>(std::ceil(v + wy)));
  const int dreq_b = dreq_mm - bias_;
  for (int by = r0 / kBlock; by <= (r1 - 1) / kBlock; ++by) {
    const int y0 = std::max(r0, by * kBlock), y1 = std::min(r1, by * kBlock + kBlock);
    for (int bx = c0 / kBlock; bx <= (c1 - 1) / kBlock; ++bx) {
      if (blk(bx, by) >= dreq_b) continue;
      const int x0 = std::max(c0, bx * kBlock), x1 = std::min(c1, bx * kBlock + kBlock);
      for (int y = y0; y < y1; ++y)
        for (int c = x0; c < x1; ++c)
          if (pix(c, y) < dreq_b) return false;
    }
  }
  return true;
}

bool PyramidInflater::expand(int col0, int row0, int dreq, Rect& e, int& dexp) {
  dexp = pix(col0, row0);
  if (dexp < dreq) return false;
  e = {col0, row0, col0 + 1, row0 + 1};
  bool r = true, t = true, l = true, b = true;
  while (r || t || l || b) {
    if (r) r = grow<Edge::kRight>(e, dreq, dexp);
    if (t) t = grow<Edge::kTop>(e, dreq, dexp);
    if (l) l = grow<Edge::kLeft>(e, dreq, dexp);
    if (b) b = grow<Edge::kBottom>(e, dreq, dexp);
  }
  return true;
}

// ---- separation predicates --------------------------------------------------

// A face clears a pixel edge `diff` beyond it (in tangent-plane
// coordinates) at depth d: at once when diff covers r at min_check_distance
// with the edge's slant factor h_edge, else when diff d covers r with the
// larger of the face's slant factor and the sampling bound s_min.
bool PyramidInflater::face_clears(double diff, double h_edge, double h_face, double s_min, double d) const {
  if (!(diff > 0.0)) return false;
  const double r = p_.radius;
  if (diff >= r * h_edge / p_.min_check_distance) return true;
  return diff * d >= r * std::max(s_min, h_face);
}
bool PyramidInflater::sep_right(int R, int c, double d) const {
  return face_clears(ax(c) - ax(R), hx(c), hx(R), su_, d);
}
bool PyramidInflater::sep_left(int L, int c, double d) const {
  return face_clears(ax(L) - ax(c + 1), hx(c + 1), hx(L), su_, d);
}
bool PyramidInflater::sep_top(int T, int y, double d) const {
  return face_clears(ay(T) - ay(y + 1), hy(y + 1), hy(T), sv_, d);
}
bool PyramidInflater::sep_bottom(int B, int y, double d) const {
  return face_clears(ay(y) - ay(B), hy(y), hy(B), sv_, d);
}

// Largest position a face may take to clear the pixel: closed form, then
// verified against the predicate (which is monotone in the position).
// s = sqrt(1 + a_point^2); returns the face coordinate in slope units.
namespace {
// Largest slope a_R < a_c with (a_c - a_R) d >= r max(s, sqrt(1 + a_R^2)) or
// (a_c - a_R) m >= r sqrt(1 + a_c^2).
double max_slope_clearing(double ac, double d, double r, double m, double s) {
  double best = ac - r * hyp(ac) / m;
  const double k = r / d;
  if (k < 1.0) {
    const double a1 = (ac - k * std::sqrt(1.0 + ac * ac - k * k)) / (1.0 - k * k);
    best = std::max(best, std::min(a1, ac - r * s / d));
  }
  return best;
}
}  // namespace

int PyramidInflater::right_allowed(int c, double d) const {
  const double a = max_slope_clearing(ax(c), d, p_.radius, p_.min_check_distance, su_);
  int R = static_cast<int>(std::floor(std::min(K_.cx + K_.fx * a, static_cast<double>(c))));
  while (R > lo_u_ && !sep_right(R, c, d)) --R;
  return R;
}
int PyramidInflater::left_allowed(int c, double d) const {
  // Mirror: slopes negate.
  const double a = -max_slope_clearing(-ax(c + 1), d, p_.radius, p_.min_check_distance, su_);
  int L = static_cast<int>(std::ceil(std::max(K_.cx + K_.fx * a, static_cast<double>(c + 1))));
  while (L < hi_u_ && !sep_left(L, c, d)) ++L;
  return L;
}
int PyramidInflater::top_allowed(int y, double d) const {
  const double b = -max_slope_clearing(-ay(y + 1), d, p_.radius, p_.min_check_distance, sv_);
  int T = static_cast<int>(std::ceil(std::max(K_.cy + K_.fy * b, static_cast<double>(y + 1))));
  while (T < hi_v_ && !sep_top(T, y, d)) ++T;
  return T;
}
int PyramidInflater::bottom_allowed(int y, double d) const {
  const double b = max_slope_clearing(ay(y), d, p_.radius, p_.min_check_distance, sv_);
  int B = static_cast<int>(std::floor(std::min(K_.cy + K_.fy * b, static_cast<double>(y))));
  while (B > lo_v_ && !sep_bottom(B, y, d)) --B;
  return B;
}

// ---- shrinking --------------------------------------------------------------

// A pixel (column c, row y, biased depth p) that the bounds f do not clear.
// Only faces on the far side of the pixel from the point can clear it, and
// each option must keep the point pixel_buffer inside; so a pixel has at most
// one lateral (right or left) and one vertical (top or bottom) option.
bool PyramidInflater::constrain_pixel(int c, int y, int p, double u, double v, Rect& f) {
  const double d = depth_of(p);
  const double buf = p_.pixel_buffer;
  int R = INT_MIN, L = INT_MAX, T = INT_MAX, B = INT_MIN;  // unusable
  if (c > u + buf) {
    const int a = right_allowed(c, d);
    if (a > u + buf) R = a;
  } else if (c + 1 < u - buf) {
    const int a = left_allowed(c, d);
    if (a < u - buf) L = a;
  }
  if (y + 1 < v - buf) {
    const int a = top_allowed(y, d);
    if (a < v - buf) T = a;
  } else if (y > v + buf) {
    const int a = bottom_allowed(y, d);
    if (a > v + buf) B = a;
  }
  // A bound that already clears it (threshold rounding of cleared()).
  if ((R != INT_MIN && R >= f.r) || (L != INT_MAX && L <= f.l) || (T != INT_MAX && T <= f.t) ||
      (B != INT_MIN && B >= f.b))
    return true;
  const bool lateral = R != INT_MIN || L != INT_MAX, vertical = T != INT_MAX || B != INT_MIN;
  if (!lateral && !vertical) return false;
  if (!lateral || !vertical) {
    // One option: every pyramid must take it, so the bound moves.
    if (R != INT_MIN) f.r = R;
    else if (L != INT_MAX) f.l = L;
    else if (T != INT_MAX) f.t = T;
    else f.b = B;
    set_faces(f);
    return true;
  }
  // Two options: which one is decided over all pixels at once (choose_rect).
  if (T != INT_MAX) {
    if (R != INT_MIN) st_tr_[T] = std::min(st_tr_[T], R);
    else st_tl_[T] = std::max(st_tl_[T], L);
  } else {
    if (R != INT_MIN) st_br_[B] = std::min(st_br_[B], R);
    else st_bl_[B] = std::max(st_bl_[B], L);
  }
  return true;
}

// Every recorded pixel asks "right face <= R or top face >= T" (or the
// mirrored pairs). For a top face at T, the pixels recorded above T are not
// cleared by it, so the right face must be <= the least R recorded at rows
// > T (a suffix minimum), the left face >= the greatest L; likewise for the
// bottom face. Only the rows where something is recorded (and the bound
// itself) are candidate positions: between them moving a face in only loses
// area. All pairs (T, B) are tried, largest possible area first, with the
// area bound cutting the search short.
bool PyramidInflater::choose_rect(double u, double v, Rect& f) {
  const double buf = p_.pixel_buffer;
  const int t_max = static_cast<int>(std::ceil(v - buf)) - 1;   // largest T < v - buf
  const int b_min = static_cast<int>(std::floor(v + buf)) + 1;  // least B > v + buf
  if (f.t > t_max || f.b < b_min) return false;
  cand_t_.clear(); cand_tr_.clear(); cand_tl_.clear();
  int sr = INT_MAX, sl = INT_MIN;
  for (int t = t_max; t >= f.t; --t) {
    if (t == f.t || st_tr_[t] != INT_MAX || st_tl_[t] != INT_MIN) {
      cand_t_.push_back(t);
      cand_tr_.push_back(sr);
      cand_tl_.push_back(sl);
    }
    sr = std::min(sr, st_tr_[t]);
    sl = std::max(sl, st_tl_[t]);
  }
  cand_b_.clear(); cand_br_.clear(); cand_bl_.clear();
  sr = INT_MAX;
  sl = INT_MIN;
  for (int b = b_min; b <= f.b; ++b) {
    if (b == f.b || st_br_[b] != INT_MAX || st_bl_[b] != INT_MIN) {
      cand_b_.push_back(b);
      cand_br_.push_back(sr);
      cand_bl_.push_back(sl);
    }
    sr = std::min(sr, st_br_[b]);
    sl = std::max(sl, st_bl_[b]);
  }
  const long wmax = f.r - f.l;
  long best = 0;
  Rect out{};
  // Candidates were collected inward-first; walk them outward-first.
  for (int i = static_cast<int>(cand_t_.size()) - 1; i >= 0; --i) {
    const int T = cand_t_[i];
    if (wmax * (f.b - T) <= best) break;
    for (int j = static_cast<int>(cand_b_.size()) - 1; j >= 0; --j) {
      const int B = cand_b_[j];
      if (wmax * (B - T) <= best) break;
      const int R = std::min({f.r, cand_tr_[i], cand_br_[j]});
      const int L = std::max({f.l, cand_tl_[i], cand_bl_[j]});
      if (!(L + buf < u && u < R - buf)) continue;
      const long area = static_cast<long>(R - L) * (B - T);
      if (area > best) {
        best = area;
        out = {L, T, R, B};
      }
    }
  }
  if (best == 0) return false;
  f = out;
  return true;
}

void PyramidInflater::set_faces(const Rect& f) {
  const double r = p_.radius;
  aR_ = ax_[f.r];
  aL_ = ax_[f.l];
  bT_ = ay_[f.t];
  bB_ = ay_[f.b];
  rsR_ = r * std::max(su_, sqx_[f.r]);
  rsL_ = r * std::max(su_, sqx_[f.l]);
  rsT_ = r * std::max(sv_, sqy_[f.t]);
  rsB_ = r * std::max(sv_, sqy_[f.b]);
}

namespace {
inline int nth(int lo, int hi, bool rev, int i) { return rev ? hi - 1 - i : lo + i; }
}  // namespace

// Pixels are visited nearest to the rectangle first (per the order flags),
// so that the obstacle that binds a face usually comes first and the
// pixels behind it are then already cleared.
bool PyramidInflater::scan_region(int c0, int c1, int y0, int y1, const Order& o, int thr, double u,
                                  double v, Rect& f) {
  if (c0 >= c1 || y0 >= y1) return true;
  if (o.col_major) std::fill(line_min_.begin() + y0, line_min_.begin() + y1, INT_MAX);
  else std::fill(line_min_.begin() + c0, line_min_.begin() + c1, INT_MAX);
  constexpr int S = kBlock * kSuper;
  const int sx0 = c0 / S, nsx = (c1 - 1) / S - sx0 + 1, sy0 = y0 / S, nsy = (y1 - 1) / S - sy0 + 1;
  const int n_outer = o.col_major ? nsx : nsy, n_inner = o.col_major ? nsy : nsx;
  for (int i = 0; i < n_outer; ++i)
    for (int j = 0; j < n_inner; ++j) {
      const int sx = nth(sx0, sx0 + nsx, o.c_rev, o.col_major ? i : j);
      const int sy = nth(sy0, sy0 + nsy, o.y_rev, o.col_major ? j : i);
      if (supers_[static_cast<std::size_t>(sy) * sw_ + sx] >= thr) continue;
      if (!scan_blocks(std::max(c0, sx * S), std::min(c1, sx * S + S), std::max(y0, sy * S),
                       std::min(y1, sy * S + S), o, thr, u, v, f))
        return false;
    }
  return true;
}

// Whole-block clearance by the face E: the block [rc0, rc1) x [ry0, ry1)
// lies beyond it, and its worst pixel (nearest the face, at the block's
// minimum depth dmin) passes the d-term, or every line passes the m-term.
// The face is a column (right, left: lines are columns, slopes ax_, m-terms
// mx_) or a row (top, bottom: ay_, my_); a line k's distance beyond the face
// is measured at its near boundary, k for right and bottom, k + 1 for left
// and top (as cleared() does per pixel).
template <PyramidInflater::Edge E>
PyramidInflater::Face PyramidInflater::face(const Rect& f) const {
  switch (E) {
    case Edge::kRight: return {f.r, aR_, rsR_};
    case Edge::kLeft: return {f.l, aL_, rsL_};
    case Edge::kTop: return {f.t, bT_, rsT_};
    default: return {f.b, bB_, rsB_};
  }
}

template <PyramidInflater::Edge E>
bool PyramidInflater::block_cleared_by(int rc0, int rc1, int ry0, int ry1, double dmin, const Rect& f) const {
  constexpr bool kColumn = E == Edge::kRight || E == Edge::kLeft;
  constexpr bool kForward = E == Edge::kRight || E == Edge::kBottom;
  const int lo = kColumn ? rc0 : ry0, hi = kColumn ? rc1 : ry1;
  const Face F = face<E>(f);
  if (kForward ? lo < F.pos : hi > F.pos) return false;  // not beyond the face
  const std::vector<double>& a = kColumn ? ax_ : ay_;
  const std::vector<double>& m = kColumn ? mx_ : my_;
  // Distance of the boundary at index i beyond the face (tangent-plane units).
  const auto beyond = [&](int i) { return kForward ? a[i] - F.slope : F.slope - a[i]; };
  if (beyond(kForward ? lo : hi) * dmin >= F.rs) return true;
  for (int k = lo; k < hi; ++k) {
    const int edge = kForward ? k : k + 1;
    if (!(beyond(edge) >= m[edge])) return false;
  }
  return true;
}

bool PyramidInflater::scan_blocks(int c0, int c1, int y0, int y1, const Order& o, int thr, double u,
                                  double v, Rect& f) {
  const int bx0 = c0 / kBlock, nbx = (c1 - 1) / kBlock - bx0 + 1;
  const int by0 = y0 / kBlock, nby = (y1 - 1) / kBlock - by0 + 1;
  const int n_outer = o.col_major ? nbx : nby, n_inner = o.col_major ? nby : nbx;
  for (int i = 0; i < n_outer; ++i)
    for (int j = 0; j < n_inner; ++j) {
      const int bx = nth(bx0, bx0 + nbx, o.c_rev, o.col_major ? i : j);
      const int by = nth(by0, by0 + nby, o.y_rev, o.col_major ? j : i);
      const int bmin = blk(bx, by);
      if (bmin >= thr) continue;
      ++counts_[CostKind::kScanBlock];
      const int rc0 = std::max(c0, bx * kBlock), rc1 = std::min(c1, bx * kBlock + kBlock);
      const int ry0 = std::max(y0, by * kBlock), ry1 = std::min(y1, by * kBlock + kBlock);
      const double dmin = depth_of(bmin);
      if (block_cleared_by<Edge::kRight>(rc0, rc1, ry0, ry1, dmin, f) ||
          block_cleared_by<Edge::kLeft>(rc0, rc1, ry0, ry1, dmin, f) ||
          block_cleared_by<Edge::kTop>(rc0, rc1, ry0, ry1, dmin, f) ||
          block_cleared_by<Edge::kBottom>(rc0, rc1, ry0, ry1, dmin, f))
        continue;
      if (!scan_pixels(rc0, rc1, ry0, ry1, o, thr, u, v, f)) return false;
    }
  return true;
}

bool PyramidInflater::scan_pixels(int rc0, int rc1, int ry0, int ry1, const Order& o, int thr, double u,
                                  double v, Rect& f) {
  // The block's pixels in the order of nth(): outer lines along the major
  // axis, inner steps along the other, each stepping +-1.
  const int npx = rc1 - rc0, npy = ry1 - ry0;
  const int c_first = o.c_rev ? rc1 - 1 : rc0, c_step = o.c_rev ? -1 : 1;
  const int y_first = o.y_rev ? ry1 - 1 : ry0, y_step = o.y_rev ? -1 : 1;
  const int m_outer = o.col_major ? npx : npy, m_inner = o.col_major ? npy : npx;
  counts_[CostKind::kScanPixel] += static_cast<std::uint64_t>(npx * npy);
  const int outer_c = o.col_major ? c_step : 0, outer_y = o.col_major ? 0 : y_step;
  const int inner_c = o.col_major ? 0 : c_step, inner_y = o.col_major ? y_step : 0;
  const std::ptrdiff_t inner_px = static_cast<std::ptrdiff_t>(inner_y) * w_ + inner_c;
  const std::uint16_t bias = static_cast<std::uint16_t>(bias_);
  for (int a = 0, c_line = c_first, y_line = y_first; a < m_outer; ++a, c_line += outer_c, y_line += outer_y) {
    const std::uint16_t* px = img_ + static_cast<std::ptrdiff_t>(y_line) * w_ + c_line;
    int c = c_line, y = y_line;
    for (int b = 0; b < m_inner; ++b, px += inner_px, c += inner_c, y += inner_y) {
      const int p = static_cast<std::uint16_t>(*px - bias);  // pix(c, y)
      if (p >= thr) continue;
      if (!take_pixel(c, y, p, o, u, v, f)) return false;
    }
  }
  return true;
}

bool PyramidInflater::take_pixel(int c, int y, int p, const Order& o, double u, double v, Rect& f) {
  // Dominance: an earlier pixel of the same line (row for sides, column
  // otherwise), nearer the rectangle and no deeper, needs at least as much
  // of every face as this one.
  int& nearest = line_min_[o.col_major ? y : c];
  if (p >= nearest) return true;
  if (dominance_) nearest = p;
  if (cleared(c, y, depth_of(p), f)) return true;
  ++counts_[CostKind::kConstrainedPixel];
  return constrain_pixel(c, y, p, u, v, f);
}

bool PyramidInflater::shrink(const Rect& e, int thr, double u, double v, Rect& f) {
  f = e;
  counts_[CostKind::kInflationLine] += static_cast<std::uint64_t>(w_ + h_);
  // Bands beyond which the m-term clears any pixel (computed exactly, no
  // monotonicity assumed).
  band_r_ = e.r;
  for (int c = w_ - 1; c >= e.r; --c)
    if (!(ax_[c] - ax_[e.r] >= mx_[c])) { band_r_ = c + 1; break; }
  band_l_ = e.l;
  for (int c = 0; c < e.l; ++c)
    if (!(ax_[e.l] - ax_[c + 1] >= mx_[c + 1])) { band_l_ = c; break; }
  band_b_ = e.b;
  for (int y = h_ - 1; y >= e.b; --y)
    if (!(ay_[y] - ay_[e.b] >= my_[y])) { band_b_ = y + 1; break; }
  band_t_ = e.t;
  for (int y = 0; y < e.t; ++y)
    if (!(ay_[e.t] - ay_[y + 1] >= my_[y + 1])) { band_t_ = y; break; }
  set_faces(f);
  std::fill(st_tr_.begin(), st_tr_.end(), INT_MAX);
  std::fill(st_tl_.begin(), st_tl_.end(), INT_MIN);
  std::fill(st_br_.begin(), st_br_.end(), INT_MAX);
  std::fill(st_bl_.begin(), st_bl_.end(), INT_MIN);
  // f holds the bounds every pyramid must keep (faces no pixel lets pass);
  // pixels they clear need nothing. The strips in line with the point
  // first: their pixels have a single option and move a bound, which then
  // clears much of the rest.
  const double buf = p_.pixel_buffer;
  const int cs0 = std::max(e.l, static_cast<int>(std::ceil(u - buf - 1.0)));
  const int cs1 = std::min(e.r, static_cast<int>(std::floor(u + buf)) + 1);
  const int ys0 = std::max(e.t, static_cast<int>(std::ceil(v - buf - 1.0)));
  const int ys1 = std::min(e.b, static_cast<int>(std::floor(v + buf)) + 1);
  if (!scan_region(cs0, cs1, e.b, band_b_, {false, false, false}, thr, u, v, f)) return false;
  if (!scan_region(cs0, cs1, band_t_, e.t, {false, false, true}, thr, u, v, f)) return false;
  if (!scan_region(e.r, band_r_, ys0, ys1, {true, false, false}, thr, u, v, f)) return false;
  if (!scan_region(band_l_, e.l, ys0, ys1, {true, true, false}, thr, u, v, f)) return false;
  // Then sides and corners, nearest to the rectangle first
  // ({col_major, c_rev, y_rev}).
  if (!scan_region(e.r, band_r_, e.t, e.b, {true, false, false}, thr, u, v, f)) return false;
  if (!scan_region(band_l_, e.l, e.t, e.b, {true, true, false}, thr, u, v, f)) return false;
  if (!scan_region(e.l, e.r, band_t_, e.t, {false, false, true}, thr, u, v, f)) return false;
  if (!scan_region(e.l, e.r, e.b, band_b_, {false, false, false}, thr, u, v, f)) return false;
  if (!scan_region(e.r, band_r_, band_t_, e.t, {false, false, true}, thr, u, v, f)) return false;
  if (!scan_region(e.r, band_r_, e.b, band_b_, {false, false, false}, thr, u, v, f)) return false;
  if (!scan_region(band_l_, e.l, band_t_, e.t, {false, true, true}, thr, u, v, f)) return false;
  if (!scan_region(band_l_, e.l, e.b, band_b_, {false, true, false}, thr, u, v, f)) return false;
  return choose_rect(u, v, f);
}

bool PyramidInflater::inflate(const Eigen::Vector3d& p_C, Pyramid& out) {
  if (img_ == nullptr) throw std::logic_error("PyramidInflater::inflate before reset");
  ++counts_[CostKind::kInflation];
  const double z = p_C.z();
  if (!(z > 0.0)) return false;
  const double u = K_.fx * p_C.x() / z + K_.cx, v = K_.fy * p_C.y() / z + K_.cy;
  const double buf = p_.pixel_buffer;
  if (!(al_ + buf < u && u < ar_ - buf && at_ + buf < v && v < ab_ - buf)) return false;
  const double dreq_m = (z + p_.radius) * 1000.0;
  if (!(dreq_m <= max_range_mm_)) return false;
  const int dreq_mm = static_cast<int>(std::ceil(dreq_m));
  if (dreq_mm > max_range_mm_) return false;
  if (!blocks_valid_) build_blocks();
  if (!window_clear(u, v, dreq_mm)) return false;
  const int col0 = static_cast<int>(std::floor(u)), row0 = static_cast<int>(std::floor(v));
  Rect e{};
  int dexp = 0;
  if (!expand(col0, row0, dreq_mm - bias_, e, dexp)) return false;
  const int thr_mm = std::min(dexp + static_cast<int>(bias_), max_range_mm_);
  const double base = thr_mm * 1e-3 - p_.radius;
  if (!(base >= z)) return false;
  su_ = hyp((u - K_.cx) / K_.fx);
  sv_ = hyp((v - K_.cy) / K_.fy);
  lo_u_ = static_cast<int>(std::floor(u + buf)) - 1;
  hi_u_ = static_cast<int>(std::ceil(u - buf)) + 1;
  lo_v_ = static_cast<int>(std::floor(v + buf)) - 1;
  hi_v_ = static_cast<int>(std::ceil(v - buf)) + 1;
  Rect f{};
  if (!shrink(e, thr_mm - bias_, u, v, f)) return false;
  if (!(f.l + buf < u && u < f.r - buf && f.t + buf < v && v < f.b - buf)) return false;
  out = Pyramid::from_bounds(f.l, f.t, f.r, f.b, base, K_);
  return true;
}

}  // namespace rappids
