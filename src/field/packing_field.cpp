/* ----------------------------------------------------------------------
   sandswim - the packing-fraction field (see packing_field.h, docs/packing.md)
------------------------------------------------------------------------- */

#include "packing_field.h"

#include <fftw3.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sandswim {
namespace field {

  namespace {

    constexpr double PI = 3.14159265358979323846;

    std::string num(double v)
    {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      // shortest representation that reads back the same
      for (int p = 1; p <= 17; p++) {
        char t[32];
        std::snprintf(t, sizeof t, "%.*g", p, v);
        if (std::strtod(t, nullptr) == v) return t;
      }
      return buf;
    }

    // the antiderivative of the half chord c(x) = sqrt(r^2 - x^2), |x| <= r
    inline double chord_integral(double r, double x)
    {
      const double c = std::sqrt(std::max(0.0, r * r - x * x));
      return 0.5 * (x * c + r * r * std::asin(std::max(-1.0, std::min(1.0, x / r))));
    }

    std::size_t nhalf(int nx)
    {
      return static_cast<std::size_t>(nx / 2 + 1);
    }

  }    // namespace

  /* ---------------------------------------------------------------------- */

  double disk_rect_area(double r, double x0, double x1, double y0, double y1)
  {
    if (!(r > 0.0)) return 0.0;
    x0 = std::max(x0, -r);
    x1 = std::min(x1, r);
    if (!(x1 > x0) || !(y1 > y0) || y0 >= r || y1 <= -r) return 0.0;
    // a cell whose four corners are inside the disk is covered whole
    const double r2 = r * r;
    const double cx = std::max(x0 * x0, x1 * x1), cy = std::max(y0 * y0, y1 * y1);
    if (cx + cy <= r2) return (x1 - x0) * (y1 - y0);
    // breakpoints of the integrand: where the chord's ends cross y0 or y1
    double pts[6];
    int n = 0;
    pts[n++] = x0;
    for (double yc : {y0, y1}) {
      if (std::fabs(yc) < r) {
        const double xs = std::sqrt(r2 - yc * yc);
        if (xs > x0 && xs < x1) pts[n++] = xs;
        if (-xs > x0 && -xs < x1) pts[n++] = -xs;
      }
    }
    pts[n++] = x1;
    for (int a = 1; a < n; a++)    // insertion sort of <= 6 points
      for (int b = a; b > 0 && pts[b] < pts[b - 1]; b--) std::swap(pts[b], pts[b - 1]);
    double area = 0.0;
    for (int k = 0; k + 1 < n; k++) {
      const double a = pts[k], b = pts[k + 1];
      if (!(b > a)) continue;
      const double m = 0.5 * (a + b);
      const double c = std::sqrt(std::max(0.0, r2 - m * m));
      const bool top_arc = c <= y1, bottom_arc = -c >= y0;    // a tie: y1 = r (or y0 = -r)
      const double top = top_arc ? c : y1, bottom = bottom_arc ? -c : y0;
      if (top <= bottom) continue;
      const double arc = chord_integral(r, b) - chord_integral(r, a);
      const double w = b - a;
      area += (top_arc ? arc : y1 * w) - (bottom_arc ? -arc : y0 * w);
    }
    return area;
  }

  double disk_segment_area(double r, double a)
  {
    if (!(r > 0.0) || a >= r) return 0.0;
    if (a <= -r) return PI * r * r;
    return r * r * std::acos(a / r) - a * std::sqrt(r * r - a * a);
  }

  /* ---------------------------------------------------------------------- */

  double PackingField::bytes_needed(int nx, int ny, bool yperiodic)
  {
    const double cells = static_cast<double>(nx) * ny;
    const double ext = yperiodic ? 1.0 : 2.0;
    // raw + smoothed, the FFT's real array, its complex array, the kernel's transform
    return 8.0 * cells * 2.0 + 8.0 * cells * ext + (16.0 + 8.0) * (nx / 2 + 1) * (ext * ny);
  }

  std::string PackingField::check(int nx, int ny, double sigma, double max_bytes, bool yperiodic)
  {
    if (nx < 1) return "nx " + std::to_string(nx) + " must be >= 1";
    if (ny < 1) return "ny " + std::to_string(ny) + " must be >= 1";
    if (!(sigma > 0.0) || !std::isfinite(sigma))
      return "sigma " + num(sigma) + " must be > 0 and finite (the Gaussian's width)";
    if (!(max_bytes > 0.0)) return "memory limit " + num(max_bytes) + " bytes must be > 0";
    const double bytes = bytes_needed(nx, ny, yperiodic);
    const double ext = yperiodic ? 1.0 : 2.0;
    if (bytes > max_bytes)
      return "grid " + std::to_string(nx) + " x " + std::to_string(ny) + " needs " + num(bytes) +
          " bytes (" + num(std::round(bytes / 1.0e6)) + " MB), above the limit of " +
          num(max_bytes) + " bytes";
    if (static_cast<double>(nx) * ny * ext > static_cast<double>(INT_MAX))
      return "grid " + std::to_string(nx) + " x " + std::to_string(ny) +
          " has more cells than FFTW's int sizes allow";
    return "";
  }

  PackingField::PackingField(int nx, int ny, double sigma, double max_bytes, bool yperiodic) :
      nx_(nx), ny_(ny), nyext_(yperiodic ? ny : 2 * ny), sigma_(sigma), yperiodic_(yperiodic)
  {
    const std::string why = check(nx, ny, sigma, max_bytes, yperiodic);
    if (!why.empty()) throw std::invalid_argument(why);
    const std::size_t cells = static_cast<std::size_t>(nx) * ny;
    raw_.assign(cells, 0.0);
    smooth_.assign(cells, 0.0);
    const std::size_t ext = static_cast<std::size_t>(nx) * nyext_;
    const std::size_t cext = nhalf(nx) * nyext_;
    in_ = static_cast<double *>(fftw_malloc(sizeof(double) * ext));
    out_ = fftw_malloc(sizeof(fftw_complex) * cext);
    if (!in_ || !out_) {
      fftw_free(in_);
      fftw_free(out_);
      throw std::invalid_argument("grid " + std::to_string(nx) + " x " + std::to_string(ny) +
                                  ": could not allocate the FFT arrays");
    }
    std::fill(in_, in_ + ext, 0.0);
    khat_.assign(cext, 0.0);
    // FFTW_ESTIMATE: deterministic plans (every MPI rank and every run takes the
    // same algorithm, so the same rounding), made without touching the arrays
    auto *out = static_cast<fftw_complex *>(out_);
    forward_ = fftw_plan_dft_r2c_2d(nyext_, nx_, in_, out, FFTW_ESTIMATE);
    backward_ = fftw_plan_dft_c2r_2d(nyext_, nx_, out, in_, FFTW_ESTIMATE);
  }

  PackingField::~PackingField()
  {
    if (forward_) fftw_destroy_plan(static_cast<fftw_plan>(forward_));
    if (backward_) fftw_destroy_plan(static_cast<fftw_plan>(backward_));
    fftw_free(in_);
    fftw_free(out_);
  }

  std::string PackingField::set_box(double xlo, double xhi, double ylo, double yhi)
  {
    if (!std::isfinite(xlo) || !std::isfinite(xhi) || !(xhi > xlo))
      return "x range " + num(xlo) + " " + num(xhi) + " is empty";
    if (!std::isfinite(ylo) || !std::isfinite(yhi) || !(yhi > ylo))
      return "y range " + num(ylo) + " " + num(yhi) + " is empty";
    const double hx = (xhi - xlo) / nx_, hy = (yhi - ylo) / ny_;
    if (hx > sigma_ || hy > sigma_)
      return "grid " + std::to_string(nx_) + " x " + std::to_string(ny_) + " over " +
          num(xhi - xlo) + " x " + num(yhi - ylo) + " has cells " + num(hx) + " x " + num(hy) +
          ", wider than sigma " + num(sigma_) +
          ": the Gaussian is not resolved (need nx >= " + num(std::ceil((xhi - xlo) / sigma_)) +
          ", ny >= " + num(std::ceil((yhi - ylo) / sigma_)) + ")";
    const bool changed = hx != hx_ || hy != hy_;
    xlo_ = xlo;
    xhi_ = xhi;
    ylo_ = ylo;
    yhi_ = yhi;
    hx_ = hx;
    hy_ = hy;
    if (changed) make_kernel();
    return "";
  }

  // the Gaussian sampled at the cell offsets, summed over its periodic images
  // (period nx hx in x, nyext hy in y: the mirrored field's period with walls),
  // each factor normalised to sum 1 (so the smoothing conserves area exactly);
  // its transform, divided by the c2r transform's factor nx * nyext
  void PackingField::make_kernel()
  {
    auto axis = [this](int n, double h) {
      std::vector<double> g(n);
      const double period = n * h;
      const int images = static_cast<int>(std::ceil(10.0 * sigma_ / period)) + 1;
      double sum = 0.0;
      for (int i = 0; i < n; i++) {
        const double d = h * (i <= n / 2 ? i : i - n);
        double v = 0.0;
        for (int m = -images; m <= images; m++) {
          const double t = (d + m * period) / sigma_;
          v += std::exp(-0.5 * t * t);
        }
        g[i] = v;
        sum += v;
      }
      for (auto &v : g) v /= sum;
      return g;
    };
    const std::vector<double> gx = axis(nx_, hx_), gy = axis(nyext_, hy_);
    for (int j = 0; j < nyext_; j++)
      for (int i = 0; i < nx_; i++) in_[static_cast<std::size_t>(j) * nx_ + i] = gy[j] * gx[i];
    fftw_execute(static_cast<fftw_plan>(forward_));
    const auto *out = static_cast<const fftw_complex *>(out_);
    const double scale = 1.0 / (static_cast<double>(nx_) * nyext_);
    for (std::size_t k = 0; k < khat_.size(); k++) khat_[k] = out[k][0] * scale;
  }

  void PackingField::clear()
  {
    std::fill(raw_.begin(), raw_.end(), 0.0);
    outside_ = 0.0;
  }

  // The cells of one disk, column by column: in the column [a, b] (relative
  // to the centre, clipped to [-r, r]) the area below the height Y is
  //   G(Y) = int over [a, b] of clamp(Y + c(x), 0, 2 c(x)) dx
  //        = Y (hi - lo) + S(hi) - S(lo)                 inside |x| <= xs(Y)
  //          + (Y >= 0 ? 2 (S(b) - S(a) - S(hi) + S(lo)) : 0)   beyond it
  // with [lo, hi] = [a, b] intersected with [-xs, xs], xs = sqrt(r^2 - Y^2),
  // S the half chord's antiderivative (S(-x) = -S(x)).  A cell's area is
  // G(y1) - G(y0).  S is evaluated once per column edge and once per row
  // edge (not per cell); the per-cell closed form disk_rect_area is the
  // reference the tests compare with.
  void PackingField::deposit(double x, double y, double r)
  {
    if (!(r > 0.0)) return;
    const double lx = xhi_ - xlo_;
    if (!(lx > 0.0)) throw std::logic_error("PackingField::deposit before set_box");
    const long i0 = static_cast<long>(std::floor((x - r - xlo_) / hx_));
    const long i1 = static_cast<long>(std::floor((x + r - xlo_) / hx_));
    long j0 = static_cast<long>(std::floor((y - r - ylo_) / hy_));
    long j1 = static_cast<long>(std::floor((y + r - ylo_) / hy_));
    if (!yperiodic_) {
      // the parts beyond the walls are not on the grid: book them
      outside_ += disk_segment_area(r, y - ylo_) + disk_segment_area(r, yhi_ - y);
      j0 = std::max(j0, 0L);
      j1 = std::min(j1, static_cast<long>(ny_) - 1);
    }
    if (j1 < j0) return;
    // the row edges relative to the centre, from the cell index in the
    // unwrapped frame (neighbouring cells share their edges exactly)
    const std::size_t nedge = static_cast<std::size_t>(j1 - j0 + 2);
    edge_y_.resize(nedge);
    edge_xs_.resize(nedge);
    edge_s_.resize(nedge);
    for (std::size_t k = 0; k < nedge; k++) {
      const double Y = ylo_ + (j0 + static_cast<long>(k)) * hy_ - y;
      edge_y_[k] = Y;
      const double xs = std::fabs(Y) < r ? std::sqrt(r * r - Y * Y) : 0.0;
      edge_xs_[k] = xs;
      edge_s_[k] = chord_integral(r, xs);
    }
    double a_prev = 0.0, s_prev = 0.0;
    bool have_prev = false;
    for (long i = i0; i <= i1; i++) {
      const double ex0 = xlo_ + i * hx_ - x, ex1 = xlo_ + (i + 1) * hx_ - x;
      const double a = std::max(ex0, -r), b = std::min(ex1, r);
      if (!(b > a)) continue;
      // S at the column's edges; the left one is the previous column's right one
      const double sa = (have_prev && a == a_prev) ? s_prev : chord_integral(r, a);
      const double sb = chord_integral(r, b);
      a_prev = b;
      s_prev = sb;
      have_prev = true;
      const double column = 2.0 * (sb - sa);
      auto G = [&](std::size_t k) {
        const double Y = edge_y_[k];
        if (Y <= -r) return 0.0;
        if (Y >= r) return column;
        const double xs = edge_xs_[k], sxs = edge_s_[k];
        const double lo = a >= -xs ? a : -xs, slo = a >= -xs ? sa : -sxs;
        const double hi = b <= xs ? b : xs, shi = b <= xs ? sb : sxs;
        if (!(hi > lo)) return Y >= 0.0 ? column : 0.0;
        const double inner = Y * (hi - lo) + (shi - slo);
        return Y >= 0.0 ? inner + 2.0 * ((sb - sa) - (shi - slo)) : inner;
      };
      const long ii = ((i % nx_) + nx_) % nx_;
      double g0 = G(0);
      for (std::size_t k = 1; k < nedge; k++) {
        const double g1 = G(k);
        const double area = g1 - g0;
        g0 = g1;
        if (!(area > 0.0)) continue;
        const long j = j0 + static_cast<long>(k) - 1;
        const long jj = yperiodic_ ? ((j % ny_) + ny_) % ny_ : j;
        raw_[static_cast<std::size_t>(jj) * nx_ + ii] += area;
      }
    }
  }

  double PackingField::deposited() const
  {
    double sum = 0.0, comp = 0.0;    // Kahan
    for (double v : raw_) {
      const double y = v - comp;
      const double t = sum + y;
      comp = (t - sum) - y;
      sum = t;
    }
    return sum;
  }

  void PackingField::smooth()
  {
    if (!(hx_ > 0.0)) throw std::logic_error("PackingField::smooth before set_box");
    const double inv_cell = 1.0 / (hx_ * hy_);
    const std::size_t n = static_cast<std::size_t>(nx_);
    for (int j = 0; j < ny_; j++)
      for (std::size_t i = 0; i < n; i++) in_[j * n + i] = raw_[j * n + i] * inv_cell;
    // walls: the mirror image of the field beyond the top wall (rows ny..2ny-1
    // = rows ny-1..0); the transform's period 2 ny then makes the bottom wall a
    // mirror too.  A convolution of this even extension is the reflecting
    // (Neumann) smoothing on [ylo, yhi] exactly.
    if (!yperiodic_)
      for (int j = ny_; j < nyext_; j++)
        std::copy(in_ + (2 * ny_ - 1 - j) * n, in_ + (2 * ny_ - j) * n, in_ + j * n);
    fftw_execute(static_cast<fftw_plan>(forward_));
    auto *out = static_cast<fftw_complex *>(out_);
    for (std::size_t k = 0; k < khat_.size(); k++) {
      out[k][0] *= khat_[k];
      out[k][1] *= khat_[k];
    }
    fftw_execute(static_cast<fftw_plan>(backward_));
    std::copy(in_, in_ + static_cast<std::size_t>(ny_) * n, smooth_.begin());
  }

  /* ---------------------------------------------------------------------- */

  std::string PackingField::check_measure(double threshold, double radius, int nshell, int nprofile)
  {
    if (!std::isfinite(threshold)) return "threshold " + num(threshold) + " must be finite";
    // a packing fraction: at or below 0 no cell is ever void, above 1 every cell is
    if (!(threshold > 0.0 && threshold <= 1.0))
      return "threshold " + num(threshold) +
          " must be in (0, 1] (a packing fraction: the void is phi below it; at or below 0 no "
          "cell is void, above 1 every cell is)";
    if (!(radius > 0.0) || !std::isfinite(radius))
      return "radius " + num(radius) +
          " must be > 0 and finite (the distance from the disks' surface)";
    if (nshell < 1) return "shells " + std::to_string(nshell) + " must be >= 1";
    if (nprofile < 2) return "profile " + std::to_string(nprofile) + " must be >= 2";
    return "";
  }

  double PackingField::sample(double x, double y) const
  {
    const double u = (x - xlo_) / hx_ - 0.5;
    double v = (y - ylo_) / hy_ - 0.5;
    if (!yperiodic_) {
      if (y < ylo_ || y > yhi_) return std::numeric_limits<double>::quiet_NaN();
      // the mirror: the field beyond the last cell centre equals that cell's
      v = std::max(0.0, std::min(static_cast<double>(ny_ - 1), v));
    }
    const double fu = std::floor(u), fv = std::floor(v);
    const double tu = u - fu, tv = v - fv;
    auto wrap = [](long k, long n) {
      return ((k % n) + n) % n;
    };
    const long i0 = wrap(static_cast<long>(fu), nx_), i1 = wrap(static_cast<long>(fu) + 1, nx_);
    long j0 = static_cast<long>(fv), j1 = j0 + 1;
    if (yperiodic_) {
      j0 = wrap(j0, ny_);
      j1 = wrap(j1, ny_);
    } else {
      j1 = std::min(j1, static_cast<long>(ny_) - 1);
    }
    auto at = [this](long i, long j) {
      return smooth_[static_cast<std::size_t>(j) * nx_ + i];
    };
    return (1 - tv) * ((1 - tu) * at(i0, j0) + tu * at(i1, j0)) +
        tv * ((1 - tu) * at(i0, j1) + tu * at(i1, j1));
  }

  Measures PackingField::measure(const Disk disks[2], double threshold, double radius, int nshell,
                                 int nprofile) const
  {
    const std::string why = check_measure(threshold, radius, nshell, nprofile);
    if (!why.empty()) throw std::invalid_argument(why);
    Measures m;
    m.nshell = nshell;
    const double lx = xhi_ - xlo_, ly = yhi_ - ylo_;
    auto image_x = [lx](double d) {
      return d - lx * std::round(d / lx);
    };
    auto image_y = [this, ly](double d) {
      return yperiodic_ ? d - ly * std::round(d / ly) : d;
    };
    std::vector<double> sum(2 * nshell, 0.0), count(2 * nshell, 0.0);
    const double cell = hx_ * hy_, width = radius / nshell;
    for (int j = 0; j < ny_; j++) {
      const double yc = ylo_ + (j + 0.5) * hy_;
      // a row farther than r + R from both centres holds no region cell
      if (std::fabs(image_y(yc - disks[0].y)) > disks[0].r + radius &&
          std::fabs(image_y(yc - disks[1].y)) > disks[1].r + radius)
        continue;
      for (int i = 0; i < nx_; i++) {
        const double xc = xlo_ + (i + 0.5) * hx_;
        double gap[2];
        bool inside = false;
        for (int d = 0; d < 2; d++) {
          const double dx = image_x(xc - disks[d].x), dy = image_y(yc - disks[d].y);
          gap[d] = std::sqrt(dx * dx + dy * dy) - disks[d].r;
          if (gap[d] <= 0.0) inside = true;
        }
        if (inside || std::min(gap[0], gap[1]) > radius) continue;
        const double phi = smooth_[static_cast<std::size_t>(j) * nx_ + i];
        m.region_area += cell;
        if (phi < threshold) m.void_area += cell;
        for (int d = 0; d < 2; d++) {
          if (gap[d] > radius) continue;
          const int k = std::min(nshell - 1, static_cast<int>(gap[d] / width));
          sum[d * nshell + k] += phi;
          count[d * nshell + k] += 1.0;
        }
      }
    }
    m.shells.resize(2 * nshell);
    for (int k = 0; k < 2 * nshell; k++)
      m.shells[k] = count[k] > 0 ? sum[k] / count[k] : std::numeric_limits<double>::quiet_NaN();
    // the axis from the posterior (disk 1) to the anterior (disk 0)
    double ex = image_x(disks[0].x - disks[1].x), ey = image_y(disks[0].y - disks[1].y);
    const double len = std::sqrt(ex * ex + ey * ey);
    if (len > 0.0) {
      ex /= len;
      ey /= len;
    } else {
      ex = 1.0;
      ey = 0.0;
    }
    m.profile_start = -(disks[1].r + radius);
    m.profile_step = (len + disks[0].r + radius - m.profile_start) / (nprofile - 1);
    m.profile.resize(nprofile);
    for (int k = 0; k < nprofile; k++) {
      const double s = m.profile_start + k * m.profile_step;
      m.profile[k] = sample(disks[1].x + s * ex, disks[1].y + s * ey);
    }
    return m;
  }

}    // namespace field
}    // namespace sandswim
