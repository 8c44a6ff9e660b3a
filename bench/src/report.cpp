// The reports of a sweep: results.json, results.csv, summary.json, the two SVG plots and the
// generated section of docs/benchmarks.md. Pure functions of the results.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/statistics_json.hpp"
#include "skylut/bench/bench_suite.hpp"

namespace skylut::bench {
namespace {

using Json = nlohmann::ordered_json;

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// 0.00853 -> "0.853 %": three significant digits (two at 1 % and above).
std::string pct(double v) {
  const double p = 100.0 * v;
  if (p == 0.0) return "0 %";
  if (p >= 100.0) return fmt("%.0f %%", p);
  if (p >= 10.0) return fmt("%.1f %%", p);
  if (p >= 1.0) return fmt("%.2f %%", p);
  if (p < 1e-3) return fmt("%.1e %%", p);
  return fmt("%.3g %%", p);
}

// 12345.6 -> "12,346"
std::string thousands(double v) {
  std::string digits = fmt("%.0f", v);
  std::string out;
  const bool negative = !digits.empty() && digits[0] == '-';
  if (negative) digits.erase(digits.begin());
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return negative ? "-" + out : out;
}

std::string ratio(double v) { return v >= 10 ? fmt("%.0f", v) : fmt("%.3g", v); }

std::string mib(std::uint64_t bytes) { return fmt("%.2f", static_cast<double>(bytes) / (1024.0 * 1024.0)); }

std::string geometry_words(const reference::Geometry& g) {
  return fmt("%.0f m", g.altitude_m) + ", " + fmt("%.2f°", g.view_zenith_deg) + ", " + fmt("%.2f°", g.sun_zenith_deg) +
         ", " + fmt("%.0f°", g.azimuth_deg);
}

Json geometry_json(const reference::Geometry& g) {
  return {{"altitude_m", g.altitude_m},
          {"view_zenith_deg", g.view_zenith_deg},
          {"sun_zenith_deg", g.sun_zenith_deg},
          {"azimuth_deg", g.azimuth_deg}};
}

const Result* find(const std::vector<Result>& results, const std::string& key) {
  for (const Result& r : results)
    if (r.key() == key) return &r;
  return nullptr;
}

std::string size_t_text(const generator::BakeOptions& b) {
  return std::to_string(b.transmittance_size_mu) + "x" + std::to_string(b.transmittance_size_r);
}
std::string size_s_text(const generator::BakeOptions& b) {
  return std::to_string(b.scattering_size_r) + "x" + std::to_string(b.scattering_size_mu) + "x" +
         std::to_string(b.scattering_size_mu_s) + "x" + std::to_string(b.scattering_size_nu);
}

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json row_json(const Result& r, const Analysis& a) {
  Json j;
  const Config& c = r.config;
  j["method"] = r.method;
  j["config"] = c.id;
  j["label"] = c.label;
  j["family"] = c.family;
  j["is_default"] = c.id == "default";
  if (c.tables) {
    j["transmittance_size"] = size_t_text(c.bake);
    j["scattering_size"] = size_s_text(c.bake);
    j["transmittance_samples"] = c.bake.transmittance_samples;
    j["scattering_samples"] = c.bake.scattering_samples;
    j["precision"] = c.bake.scattering_precision == lut_formats::Precision::float16 ? "half" : "float";
    j["view_steps"] = nullptr;
    j["light_steps"] = nullptr;
  } else {
    for (const char* k : {"transmittance_size", "scattering_size", "transmittance_samples", "scattering_samples",
                          "precision"})
      j[k] = nullptr;
    j["view_steps"] = c.view_steps;
    j["light_steps"] = c.light_steps;
  }
  j["transmittance_texels"] = r.transmittance_texels;
  j["scattering_texels"] = r.scattering_texels;
  j["bake_runs"] = r.bake_runs;
  j["bake_kernel_s"] = r.bake_kernel_s;
  j["bake_transmittance_kernel_s"] = r.bake_transmittance_kernel_s;
  j["bake_scattering_kernel_s"] = r.bake_scattering_kernel_s;
  j["bake_wall_s"] = r.bake_wall_s;
  j["table_bytes"] = r.table_bytes;
  j["gpu_bytes"] = r.gpu_bytes;
  j["ns_per_pixel"] = r.ns_per_pixel;
  j["ns_per_pixel_min"] = r.ns_per_pixel_min;
  j["ns_per_pixel_max"] = r.ns_per_pixel_max;
  j["rays_per_dispatch"] = r.rays_per_dispatch;
  j["dispatches"] = r.dispatches;
  j["cost_clock"] = r.cost_clock;
  // An infinite error (a NaN or Inf value) is null in JSON, an empty cell in the CSV; the
  // *_non_finite counts say how many geometries made it so.
  const ErrorStats& d = r.errors.sun_up;
  j["rel_err_count"] = d.count;
  j["rel_err_median"] = accuracy::number_or_null(d.median);
  j["rel_err_p99"] = accuracy::number_or_null(d.p99);
  j["rel_err_max"] = accuracy::number_or_null(d.max);
  j["rel_err_max_at"] = geometry_json(d.max_at);
  j["all_suns_median"] = accuracy::number_or_null(r.errors.all_suns.median);
  j["all_suns_p99"] = accuracy::number_or_null(r.errors.all_suns.p99);
  j["all_suns_max"] = accuracy::number_or_null(r.errors.all_suns.max);
  j["all_suns_max_at"] = geometry_json(r.errors.all_suns.max_at);
  j["transmittance_median"] = accuracy::number_or_null(r.errors.transmittance.median);
  j["transmittance_p99"] = accuracy::number_or_null(r.errors.transmittance.p99);
  j["transmittance_max"] = accuracy::number_or_null(r.errors.transmittance.max);
  j["transmittance_max_at"] = geometry_json(r.errors.transmittance.max_at);
  // The float32 contract: against the reference at the float32 inputs the runtime received.
  j["transmittance_at_float_p99"] = accuracy::number_or_null(r.errors.transmittance_at_float.p99);
  j["transmittance_at_float_max"] = accuracy::number_or_null(r.errors.transmittance_at_float.max);
  j["transmittance_at_float_max_at"] = geometry_json(r.errors.transmittance_at_float.max_at);
  j["rel_err_non_finite"] = d.non_finite;
  j["all_suns_non_finite"] = r.errors.all_suns.non_finite;
  j["transmittance_non_finite"] = r.errors.transmittance.non_finite;
  // The twilight set (geometry-set --focus twilight): radiance over all its suns (floored like
  // all_suns), and transmittance.
  const SkyErrors& t = r.twilight_errors;
  j["twilight_count"] = t.all_suns.count;
  j["twilight_median"] = accuracy::number_or_null(t.all_suns.median);
  j["twilight_p99"] = accuracy::number_or_null(t.all_suns.p99);
  j["twilight_max"] = accuracy::number_or_null(t.all_suns.max);
  j["twilight_max_at"] = geometry_json(t.all_suns.max_at);
  j["twilight_transmittance_p99"] = accuracy::number_or_null(t.transmittance.p99);
  j["twilight_transmittance_max"] = accuracy::number_or_null(t.transmittance.max);
  j["twilight_transmittance_at_float_p99"] = accuracy::number_or_null(t.transmittance_at_float.p99);
  j["twilight_transmittance_at_float_max"] = accuracy::number_or_null(t.transmittance_at_float.max);
  j["twilight_non_finite"] = t.all_suns.non_finite;
  j["pareto"] = std::find(a.pareto.begin(), a.pareto.end(), r.key()) != a.pareto.end();
  if (!c.tables) {
    Json dom = nullptr;
    for (const Dominance& x : a.dominance)
      if (x.raymarch == c.id) dom = x.dominated ? Json(x.by) : Json(nullptr);
    j["dominated_by"] = dom;
  } else {
    j["dominated_by"] = nullptr;
  }
  return j;
}

Json fit_json(const GrowthFit& f) {
  return {{"points", f.points},
          {"exponent_work", optional_number(f.exponent_work)},
          {"r2_work", f.r2_work},
          {"exponent_texels", optional_number(f.exponent_texels)},
          {"exponent_samples", optional_number(f.exponent_samples)},
          {"r2", f.r2},
          {"ns_per_texel_node_min", f.ns_per_unit_min},
          {"ns_per_texel_node_median", f.ns_per_unit_median},
          {"ns_per_texel_node_max", f.ns_per_unit_max},
          {"affine_fixed_s", optional_number(f.fixed_s)},
          {"affine_ns_per_texel_node", optional_number(f.ns_per_unit)},
          {"affine_r2", f.r2_affine}};
}

Json knee_json(const Knee& k) {
  Json j;
  j["curve"] = k.curve;
  j["x"] = k.x;
  j["y"] = k.y;
  j["found"] = k.found;
  j["knee"] = k.found ? Json(k.curve[k.index]) : Json(nullptr);
  j["distance"] = k.distance;
  j["slope"] = optional_number(k.slope);
  return j;
}

// Linear within 10 % per doubling: |e - 1| <= 0.1.
bool linear(const std::optional<double>& e) { return e && std::abs(*e - 1.0) <= 0.1; }
const char* growth_word(double e) { return e < 0.9 ? "sublinear" : e > 1.1 ? "superlinear" : "linear"; }

// --- SVG -----------------------------------------------------------------------------------

std::string xml(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '&') o += "&amp;";
    else if (ch == '<') o += "&lt;";
    else if (ch == '>') o += "&gt;";
    else if (ch == '"') o += "&quot;";
    else o += ch;
  }
  return o;
}

struct Series {
  std::string name, colour;
  char shape;  // 'o' circle, 's' square, '^' triangle, 'd' diamond
};
struct Point {
  double x, y;
  std::size_t series;
  std::string label;
  bool labelled;            // emphasised, label always drawn
  bool label_if_room = true;  // otherwise: label drawn where it overlaps nothing
};
struct Line {
  std::vector<std::pair<double, double>> xy;
  std::string colour, dash;
  bool steps;  // a staircase: across, then down
  std::string name;
};

struct LogAxis {
  double lo = 1, hi = 10;  // decades
  void fit(double min, double max) {
    lo = std::pow(10.0, std::floor(std::log10(min)));
    hi = std::pow(10.0, std::ceil(std::log10(max)));
    if (hi <= lo) hi = lo * 10;
  }
  double frac(double v) const { return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)); }
};

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

std::string marker(char shape, double x, double y, const std::string& colour, bool emphasis) {
  const double r = emphasis ? 5.5 : 4.0;
  const std::string stroke = emphasis ? "#000" : colour;
  std::string style = "fill=\"" + colour + "\" stroke=\"" + stroke + "\" stroke-width=\"1\" fill-opacity=\"0.85\"";
  char buf[320];
  switch (shape) {
    case 's':
      std::snprintf(buf, sizeof buf, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" %s/>", x - r, y - r,
                    2 * r, 2 * r, style.c_str());
      break;
    case '^':
      std::snprintf(buf, sizeof buf, "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" %s/>", x, y - 1.3 * r,
                    x - 1.2 * r, y + 0.8 * r, x + 1.2 * r, y + 0.8 * r, style.c_str());
      break;
    case 'd':
      std::snprintf(buf, sizeof buf, "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f %.1f,%.1f\" %s/>", x, y - 1.3 * r,
                    x + 1.3 * r, y, x, y + 1.3 * r, x - 1.3 * r, y, style.c_str());
      break;
    default:
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" %s/>", x, y, r, style.c_str());
  }
  return buf;
}

std::string tick_text(double v, bool percent_axis) {
  if (percent_axis) {
    const double p = 100.0 * v;
    return (p >= 1 ? fmt("%.0f", p) : fmt("%.3g", p)) + " %";
  }
  if (v >= 1) return thousands(v);
  return fmt("%.3g", v);
}

std::string plot_svg(const std::string& title, const std::string& subtitle, const std::string& x_label,
                     const std::string& y_label, bool x_percent, const std::vector<Series>& series,
                     const std::vector<Point>& points, const std::vector<Line>& lines) {
  const double W = 960, H = 640, left = 84, right = 24, top = 64, bottom = 70;
  const double pw = W - left - right, ph = H - top - bottom;
  LogAxis ax, ay;
  double xmin = 1e300, xmax = 0, ymin = 1e300, ymax = 0;
  for (const Point& p : points) {
    if (!(p.x > 0 && p.y > 0)) continue;
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  if (xmax == 0) xmin = 1, xmax = 10, ymin = 1e-3, ymax = 1e-2;
  ax.fit(xmin, xmax);
  ay.fit(ymin, ymax);
  auto px = [&](double x) { return left + ax.frac(x) * pw; };
  auto py = [&](double y) { return top + (1.0 - ay.frac(y)) * ph; };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  s << "<text x=\"" << W / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"17\" font-weight=\"bold\">" << xml(title)
    << "</text>\n";
  s << "<text x=\"" << W / 2 << "\" y=\"44\" text-anchor=\"middle\" font-size=\"11\" fill=\"#444\">" << xml(subtitle)
    << "</text>\n";
  // Grid: decades, and 2 and 5 within them.
  auto grid = [&](const LogAxis& a, bool is_x) {
    const bool pct_axis = is_x ? x_percent : true;
    const double decades = std::log10(a.hi) - std::log10(a.lo);
    for (double d = a.lo; d <= a.hi * 1.0001; d *= 10) {
      for (int m : {1, 2, 3, 4, 5, 6, 7, 8, 9}) {
        const double v = d * m;
        if (v > a.hi * 1.0001) break;
        const bool major = m == 1;
        const bool labelled = major || (decades <= 3 && (m == 2 || m == 5));
        char line[200];
        if (is_x)
          std::snprintf(line, sizeof line, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>", px(v),
                        top, px(v), top + ph, major ? "#bbb" : "#eee");
        else
          std::snprintf(line, sizeof line, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>", left,
                        py(v), left + pw, py(v), major ? "#bbb" : "#eee");
        s << line << "\n";
        if (!labelled) continue;
        if (is_x)
          s << "<text x=\"" << fmt("%.1f", px(v)) << "\" y=\"" << top + ph + 18
            << "\" text-anchor=\"middle\" font-size=\"11\">" << xml(tick_text(v, pct_axis)) << "</text>\n";
        else
          s << "<text x=\"" << left - 6 << "\" y=\"" << fmt("%.1f", py(v) + 4)
            << "\" text-anchor=\"end\" font-size=\"11\">" << xml(tick_text(v, pct_axis)) << "</text>\n";
      }
    }
  };
  grid(ax, true);
  grid(ay, false);
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#333\"/>\n";
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 22 << "\" text-anchor=\"middle\" font-size=\"13\">"
    << xml(x_label) << "</text>\n";
  s << "<text transform=\"translate(20," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">"
    << xml(y_label) << "</text>\n";
  // Lines under the points.
  for (const Line& l : lines) {
    if (l.xy.size() < 2) continue;
    std::string d;
    for (std::size_t i = 0; i < l.xy.size(); ++i) {
      const double x = px(l.xy[i].first), y = py(l.xy[i].second);
      if (i == 0) d += fmt("M%.1f", x) + fmt(",%.1f", y);
      else if (l.steps) d += fmt(" H%.1f", x) + fmt(" V%.1f", y);
      else d += fmt(" L%.1f", x) + fmt(",%.1f", y);
    }
    s << "<path d=\"" << d << "\" fill=\"none\" stroke=\"" << l.colour << "\" stroke-width=\"1.6\""
      << (l.dash.empty() ? "" : " stroke-dasharray=\"" + l.dash + "\"") << "/>\n";
  }
  // Points, then labels placed where they overlap neither points nor other labels.
  std::vector<Box> taken;
  for (const Point& p : points) {
    if (!(p.x > 0 && p.y > 0)) continue;
    const Series& se = series[p.series];
    s << marker(se.shape, px(p.x), py(p.y), se.colour, p.labelled) << "\n";
    taken.push_back({px(p.x) - 5, py(p.y) - 5, px(p.x) + 5, py(p.y) + 5});
  }
  std::vector<const Point*> label_order;  // the emphasised labels first: they get the room
  for (const Point& p : points)
    if (p.labelled) label_order.push_back(&p);
  for (const Point& p : points)
    if (!p.labelled) label_order.push_back(&p);
  for (const Point* pp : label_order) {
    const Point& p = *pp;
    if (!(p.labelled || p.label_if_room) || !(p.x > 0 && p.y > 0)) continue;
    const double x = px(p.x), y = py(p.y);
    const double w = 6.2 * static_cast<double>(p.label.size()), h = 12;
    struct Try {
      double dx, dy;
      const char* anchor;
    };
    const Try tries[] = {{8, 4, "start"}, {-8, 4, "end"}, {8, -9, "start"}, {8, 15, "start"}, {-8, -9, "end"},
                         {-8, 15, "end"}, {0, -12, "middle"}, {0, 20, "middle"}, {8, -22, "start"}, {8, 28, "start"},
                         {-8, -22, "end"}, {-8, 28, "end"}};
    const Try* chosen = nullptr;
    Box chosen_box{};
    Box first_box{};
    for (const Try& t : tries) {
      const double x0 = std::string(t.anchor) == "start" ? x + t.dx : std::string(t.anchor) == "end" ? x + t.dx - w
                                                                                                       : x - w / 2;
      const Box b{x0, y + t.dy - h + 2, x0 + w, y + t.dy + 2};
      const bool inside = b.x0 >= left && b.x1 <= left + pw && b.y0 >= top && b.y1 <= top + ph;
      const bool free = std::none_of(taken.begin(), taken.end(), [&](const Box& o) { return b.overlaps(o); });
      if (inside && free) {
        chosen = &t;
        chosen_box = b;
        break;
      }
      if (&t == &tries[0]) first_box = b;
    }
    if (!chosen) {
      if (!p.labelled) continue;  // no room: this one goes without
      chosen = &tries[0];
      chosen_box = first_box;
    }
    taken.push_back(chosen_box);
    s << "<text x=\"" << fmt("%.1f", x + chosen->dx) << "\" y=\"" << fmt("%.1f", y + chosen->dy) << "\" text-anchor=\""
      << chosen->anchor << "\" font-size=\"10.5\" fill=\"#222\">" << xml(p.label) << "</text>\n";
  }
  // Legend (top right, inside the plot).
  double ly = top + 16;
  const double lx = left + pw - 250;
  std::size_t rows = series.size();
  for (const Line& l : lines) rows += l.name.empty() ? 0 : 1;
  s << "<rect x=\"" << lx - 10 << "\" y=\"" << top + 4 << "\" width=\"256\" height=\"" << 18.0 * static_cast<double>(rows) + 8
    << "\" fill=\"#fff\" fill-opacity=\"0.9\" stroke=\"#999\"/>\n";
  for (const Series& se : series) {
    s << marker(se.shape, lx + 4, ly - 4, se.colour, false) << "<text x=\"" << lx + 16 << "\" y=\"" << ly
      << "\" font-size=\"12\">" << xml(se.name) << "</text>\n";
    ly += 18;
  }
  for (const Line& l : lines) {
    if (l.name.empty()) continue;
    s << "<line x1=\"" << lx - 4 << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 12 << "\" y2=\"" << ly - 4
      << "\" stroke=\"" << l.colour << "\" stroke-width=\"1.6\""
      << (l.dash.empty() ? "" : " stroke-dasharray=\"" + l.dash + "\"") << "/><text x=\"" << lx + 16 << "\" y=\"" << ly
      << "\" font-size=\"12\">" << xml(l.name) << "</text>\n";
    ly += 18;
  }
  s << "</svg>\n";
  return s.str();
}

// Slowest over fastest round of each row, the median over the rows (1 if unknown).
double median_spread(const std::vector<Result>& results) {
  std::vector<double> v;
  for (const Result& r : results)
    if (r.ns_per_pixel_min > 0) v.push_back(r.ns_per_pixel_max / r.ns_per_pixel_min);
  if (v.empty()) return 1.0;
  return accuracy::quantile(v, 0.5);  // rank floor(n / 2), as the error medians
}

std::string run_subtitle(const RunInfo& info) {
  return info.atmosphere + ", " + thousands(static_cast<double>(info.geometries)) + " geometries, " + info.vulkan_device +
         ", " + info.date_utc +
         (info.selection ? " (--configs)" : info.quick ? " (--quick)" : " (full sweep)");
}

}  // namespace

std::string results_json(const std::vector<Result>& results, const Analysis& analysis) {
  Json a = Json::array();
  for (const Result& r : results) a.push_back(row_json(r, analysis));
  return a.dump(2) + "\n";
}

std::string results_csv(const std::vector<Result>& results, const Analysis& analysis) {
  const char* columns[] = {"method", "config", "family", "is_default", "transmittance_size", "scattering_size",
                           "transmittance_samples", "scattering_samples", "precision", "view_steps", "light_steps",
                           "transmittance_texels", "scattering_texels", "bake_runs", "bake_kernel_s",
                           "bake_transmittance_kernel_s", "bake_scattering_kernel_s", "bake_wall_s", "table_bytes",
                           "gpu_bytes", "ns_per_pixel", "ns_per_pixel_min", "ns_per_pixel_max", "rays_per_dispatch", "dispatches", "cost_clock",
                           "rel_err_count", "rel_err_median", "rel_err_p99", "rel_err_max", "all_suns_median",
                           "all_suns_p99", "all_suns_max", "transmittance_median", "transmittance_p99",
                           "transmittance_max", "pareto", "dominated_by"};
  std::string out;
  for (const char* c : columns) out += std::string(out.empty() ? "" : ",") + c;
  for (const char* c : {"rel_err_max_altitude_m", "rel_err_max_view_zenith_deg", "rel_err_max_sun_zenith_deg",
                        "rel_err_max_azimuth_deg"})
    out += std::string(",") + c;
  // Last, so that the columns before keep their places.
  const char* non_finite_columns[] = {"rel_err_non_finite", "all_suns_non_finite", "transmittance_non_finite",
                                      "twilight_count", "twilight_median", "twilight_p99", "twilight_max",
                                      "twilight_transmittance_p99", "twilight_transmittance_max",
                                      "twilight_non_finite", "transmittance_at_float_p99",
                                      "transmittance_at_float_max", "twilight_transmittance_at_float_p99",
                                      "twilight_transmittance_at_float_max"};
  for (const char* c : non_finite_columns) out += std::string(",") + c;
  out += "\n";
  for (const Result& r : results) {
    const Json j = row_json(r, analysis);
    std::string line;
    for (const char* c : columns) {
      const Json& v = j[c];
      std::string cell;
      if (v.is_null()) cell = "";
      else if (v.is_string()) cell = v.get<std::string>();
      else if (v.is_boolean()) cell = v.get<bool>() ? "true" : "false";
      else cell = v.dump();
      if (cell.find_first_of(",\"") != std::string::npos) {
        std::string q = "\"";
        for (char ch : cell) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        cell = q + "\"";
      }
      line += (line.empty() && c == columns[0] ? "" : ",") + cell;
    }
    const reference::Geometry& g = r.errors.sun_up.max_at;
    for (double v : {g.altitude_m, g.view_zenith_deg, g.sun_zenith_deg, g.azimuth_deg}) line += "," + Json(v).dump();
    for (const char* c : non_finite_columns) line += "," + (j[c].is_null() ? std::string() : j[c].dump());
    out += line + "\n";
  }
  return out;
}

std::string summary_json(const RunInfo& info, const std::vector<Result>& results, const Analysis& a,
                         const std::vector<std::filesystem::path>& files) {
  Json j;
  j["command"] = info.command;
  j["date_utc"] = info.date_utc;
  j["skylut_version"] = info.version;
  j["quick"] = info.quick;
  j["selection"] = info.selection;
  j["atmosphere"] = info.atmosphere;
  j["opencl_device"] = info.opencl_device;
  j["vulkan_device"] = info.vulkan_device;
  j["vulkan_driver"] = info.vulkan_driver;
  j["geometries"] = info.geometries;
  j["sun_up_geometries"] = info.sun_up_geometries;
  j["twilight_geometries"] = info.twilight_geometries;
  j["reference_tolerance"] = info.reference_tolerance;
  j["reference_max_error_estimate"] = info.reference_max_error_estimate;
  j["reference_s"] = info.reference_s;
  j["reference_from_cache"] = info.reference_from_cache;
  j["repetitions"] = info.repetitions;
  j["bake_runs"] = info.bake_runs;
  j["rows"] = results.size();
  j["wall_s"] = info.wall_s;
  j["load_average_start"] = info.load_start;
  j["load_average_end"] = info.load_end;

  if (a.default_row) {
    const Result& d = results[*a.default_row];
    j["default"] = {{"ns_per_pixel", d.ns_per_pixel}, {"rel_err_median", d.errors.sun_up.median},
                    {"rel_err_p99", d.errors.sun_up.p99}, {"rel_err_max", d.errors.sun_up.max},
                    {"all_suns_p99", d.errors.all_suns.p99}, {"twilight_median", d.twilight_errors.all_suns.median},
                    {"twilight_p99", d.twilight_errors.all_suns.p99}, {"twilight_max", d.twilight_errors.all_suns.max},
                    {"bake_kernel_s", d.bake_kernel_s}, {"table_bytes", d.table_bytes}};
  } else {
    j["default"] = nullptr;
  }
  j["pareto"] = a.pareto;
  j["all_raymarch_dominated"] = a.all_raymarch_dominated;
  Json dom = Json::array();
  for (const Dominance& d : a.dominance)
    dom.push_back({{"raymarch", d.raymarch}, {"ns_per_pixel", d.raymarch_ns}, {"rel_err_p99", d.raymarch_p99},
                   {"dominated", d.dominated}, {"by", d.dominated ? Json(d.by) : Json(nullptr)},
                   {"by_ns_per_pixel", d.by_ns}, {"by_rel_err_p99", d.by_p99}});
  j["dominance"] = dom;
  j["bytes_linear_in_texels"] = a.bytes_linear;
  j["scattering_kernel_growth"] = fit_json(a.scattering_kernel);
  j["transmittance_kernel_growth"] = fit_json(a.transmittance_kernel);
  j["bake_wall_growth"] = fit_json(a.bake_wall);
  j["knee_table_size"] = knee_json(a.size_knee);
  j["knee_samples"] = knee_json(a.samples_knee);
  j["knee_raymarch"] = knee_json(a.raymarch_knee);
  j["knee_pareto_front"] = knee_json(a.front_knee);
  Json f = Json::array();
  for (const auto& p : files) f.push_back(p.string());
  j["files"] = f;
  return j.dump(2) + "\n";
}

std::string pareto_svg(const std::vector<Result>& results, const Analysis& a, const RunInfo& info) {
  const std::vector<Series> series = {{"tables, hardware filtering (lut)", "#1f77b4", 'o'},
                                      {"tables, manual filtering (lut-manual)", "#2ca02c", 's'},
                                      {"ray-march (view x light steps)", "#d62728", '^'}};
  std::vector<Point> points;
  std::vector<std::pair<double, double>> front;
  for (const std::string& k : a.pareto)
    if (const Result* r = find(results, k)) front.emplace_back(r->ns_per_pixel, r->errors.sun_up.p99);
  for (const Result& r : results) {
    const bool on_front = std::find(a.pareto.begin(), a.pareto.end(), r.key()) != a.pareto.end();
    const std::size_t s = r.method == "lut" ? 0 : r.method == "lut-manual" ? 1 : 2;
    const bool labelled = on_front || s == 2 || r.config.id == "default";
    std::string label = s == 2 ? r.config.id.substr(3) : r.config.id + (s == 1 ? " (manual)" : "");
    points.push_back({r.ns_per_pixel, r.errors.sun_up.p99, s, label, labelled});
  }
  return plot_svg("Sky error against GPU cost: skylut bench", run_subtitle(info),
                  "GPU time per pixel, ns (log)", "sky radiance relative error, sun up, p99 (log)", false, series, points,
                  {{front, "#555", "6,4", true, "Pareto front"}});
}

std::string table_sizes_svg(const std::vector<Result>& results, const Analysis& a, const RunInfo& info) {
  (void)a;
  const std::vector<Series> series = {{"scattering scaled on all axes", "#1f77b4", 'o'},
                                      {"one axis halved or doubled", "#ff7f0e", 's'},
                                      {"quadrature nodes, half floats", "#9467bd", 'd'}};
  std::vector<Point> points;
  std::vector<std::pair<double, double>> scale;
  for (const Result& r : results) {
    if (!r.config.tables || r.method != "lut") continue;
    const std::string& f = r.config.family;
    const double x = static_cast<double>(r.table_bytes) / (1024.0 * 1024.0);
    const std::size_t s = (f == kFamilyScatteringScale || f == kFamilyDefault) ? 0
                          : (f == kFamilyScatteringAxis || f == kFamilyTransmittance) ? 1
                                                                                        : 2;
    if (s == 0) scale.emplace_back(x, r.errors.sun_up.p99);
    points.push_back({x, r.errors.sun_up.p99, s, r.config.id, s == 0 || r.config.id == "half"});
  }
  std::sort(scale.begin(), scale.end());
  return plot_svg("Table error against table size: skylut bench", run_subtitle(info),
                  "table texel data, MiB (log)", "sky radiance relative error, sun up, p99 (log)", false, series, points,
                  {{scale, "#1f77b4", "", false, "scattering scaled (x1/8 ... x4 texels)"}});
}

std::string markdown_section(const RunInfo& info, const std::vector<Result>& results, const Analysis& a,
                             const ReportLinks& links) {
  std::ostringstream m;
  std::size_t n_tables = 0, n_rm = 0;
  std::set<std::string> table_configs;
  for (const Result& r : results) {
    if (r.config.tables) table_configs.insert(r.config.id);
    else ++n_rm;
  }
  n_tables = table_configs.size();
  const Result* def = a.default_row ? &results[*a.default_row] : nullptr;

  m << "*Generated by `skylut bench`; the text between the `skylut bench` markers is rewritten by each run "
       "(`"
    << info.command << "`), edit outside them.*\n\n";
  m << "Measured " << info.date_utc << " in one run of " << fmt("%.0f", info.wall_s) << " s ("
    << (info.selection ? "selected configurations, `--configs`" : info.quick ? "`--quick`" : "full sweep") << "): " << n_tables << " table configurations, " << n_rm
    << " ray-march settings. OpenCL: " << (info.opencl_device.empty() ? "(not used)" : info.opencl_device)
    << ". Vulkan: " << info.vulkan_driver << ".\n\n";
  m << "- **Error**: sky radiance relative error with the sun up (docs/accuracy.md; max over the channels, "
    << thousands(static_cast<double>(info.sun_up_geometries)) << " of the " << thousands(static_cast<double>(info.geometries))
    << " geometries of `skylut geometry-set --preset " << info.atmosphere
    << "`) of the GLSL runtime's output on Vulkan against the double reference (tolerance "
    << fmt("%.0e", info.reference_tolerance) << ", largest error estimate " << fmt("%.1e", info.reference_max_error_estimate)
    << "). `all suns p99`: every geometry, floor 1e-4 × noon; `T p99`: the transmittance; `T max (float in)`: its "
       "largest error against the reference at the float32 altitude and view cosine the runtime received (the float32 "
       "contract, max ≤ 1e-4: docs/accuracy.md \"Float32 transmittance at grazing rays\"), on the fixed and (`twilight T "
       "max`) the twilight set. `twilight p99` / `twilight max`: "
       "all suns on the "
    << thousands(static_cast<double>(info.twilight_geometries))
    << " geometries of `skylut geometry-set --focus twilight` (the golden and the blue hour: suns at zenith 85–100°, "
       "views near the horizon, cameras near the ground; same floor), against their own reference.\n";
  m << "- **Cost**: GPU time (timestamps) of a dispatch of the set repeated to at least 250 ms (at most 200,000 "
       "rays), radiance only, divided by the rays: the median of "
    << info.repetitions
    << " rounds, each timing every row once (the second of two back-to-back dispatches), so that a change in the "
       "machine's load reaches all rows alike.\n";
  m << "- **Bake**: best of " << info.bake_runs
    << " in-memory bakes (`OpenClGenerator::bake`: the first in the configuration's turn, the others in rounds "
       "between the timing rounds); kernels from OpenCL profiling events, wall = the whole call. "
       "**Bytes**: the texel data at the stored precision (transmittance 3 channels × 4 B, scattering 6 channels × "
       "4 B, or 2 B in half); the runtime uploads RGBA32F textures (`gpu_bytes` in the data).\n";
  if (info.load_start >= 0)
    m << "- **Machine load**: 1-minute load average " << fmt("%.1f", info.load_start) << " at the start, "
      << fmt("%.1f", info.load_end) << " at the end"
      << "; the rounds' spread (slowest / fastest round of a row, median over the rows): "
      << fmt("%.2f", median_spread(results)) << "x.\n";
  m << "- Data: [results.json](" << links.results_json << "), [results.csv](" << links.results_csv << "), [summary.json]("
    << links.summary_json << "); plots below. Compare ratios within this run, not absolute times across runs.\n\n";

  m << "### What the numbers show\n\n";
  // 1. Dominance.
  {
    std::size_t dominated = 0;
    for (const Dominance& d : a.dominance) dominated += d.dominated ? 1 : 0;
    m << "**1. Is every ray-march setting dominated by a table setting (lower p99 at lower cost)? ";
    if (a.dominance.empty()) m << "Not measured** (no ray-march settings in this run).\n\n";
    else if (a.table_rows == 0) m << "Not measured** (no table settings in this run).\n\n";
    else if (a.all_raymarch_dominated) m << "Yes**: all " << a.dominance.size() << " are.\n\n";
    else
      m << "No**: " << dominated << " of " << a.dominance.size() << " are; the counterexamples are marked below.\n\n";
    for (const Dominance& d : a.dominance) {
      m << "- " << d.raymarch.substr(3) << " (" << thousands(d.raymarch_ns) << " ns, p99 " << pct(d.raymarch_p99) << "): ";
      if (d.dominated) {
        m << "dominated by `" << d.by << "` (" << thousands(d.by_ns) << " ns, p99 " << pct(d.by_p99) << ": "
          << ratio(d.raymarch_ns / d.by_ns) << "x cheaper, " << ratio(d.raymarch_p99 / d.by_p99) << "x more accurate).\n";
      } else {
        const Result* c = find(results, d.cheapest_table);
        const Result* b = find(results, d.best_table);
        m << "**not dominated**";
        if (c && c->ns_per_pixel >= d.raymarch_ns)
          m << ": cheaper than every table setting (the cheapest, `" << c->key() << "`, costs "
            << thousands(c->ns_per_pixel) << " ns, " << ratio(c->ns_per_pixel / d.raymarch_ns) << "x; it has p99 "
            << pct(c->errors.sun_up.p99) << ")";
        if (b && b->errors.sun_up.p99 >= d.raymarch_p99)
          m << (c && c->ns_per_pixel >= d.raymarch_ns ? "; and " : ": ") << "more accurate than every table setting "
            << "(the most accurate, `" << b->key() << "`, has p99 " << pct(b->errors.sun_up.p99) << " at "
            << thousands(b->ns_per_pixel) << " ns, " << ratio(d.raymarch_ns / b->ns_per_pixel) << "x cheaper)";
        if (!(c && c->ns_per_pixel >= d.raymarch_ns) && !(b && b->errors.sun_up.p99 >= d.raymarch_p99))
          m << ": no table setting is both cheaper and more accurate";
        m << ".\n";
      }
    }
    m << "\n";
  }
  // 2. Growth.
  {
    const GrowthFit& s = a.scattering_kernel;
    const GrowthFit& t = a.transmittance_kernel;
    m << "**2. How bake time and bytes grow with the table size.** ";
    if (a.table_rows == 0) {
      m << "Not measured (no table settings in this run).\n\n";
    } else {
      m << "Bytes: " << (a.bytes_linear ? "exactly" : "**not** exactly")
        << " 12 B per transmittance texel + 24 B (float) or 12 B (half) per scattering texel in every configuration: "
           "linear in the texels, independent of the quadrature nodes.\n\n";
      auto fit_line = [&](const char* what, const GrowthFit& f) {
        m << "- " << what << ": ";
        if (!f.exponent_work) {
          m << "not enough distinct sizes in this run to fit.\n";
          return;
        }
        m << "∝ (texels × nodes)^" << fmt("%.2f", *f.exponent_work) << " (least squares in log space, R² "
          << fmt("%.3f", f.r2_work) << ", " << f.points << " configurations): linear in texels × nodes **"
          << (linear(f.exponent_work) ? "yes" : "no") << "** (criterion: exponent within 1 ± 0.1).";
        if (f.exponent_texels || f.exponent_samples) {
          m << " Separately:";
          if (f.exponent_texels) m << " texels^" << fmt("%.2f", *f.exponent_texels) << " (" << growth_word(*f.exponent_texels) << ")";
          if (f.exponent_texels && f.exponent_samples) m << ",";
          if (f.exponent_samples) {
            m << " nodes^" << fmt("%.2f", *f.exponent_samples) << " (" << growth_word(*f.exponent_samples);
            if (*f.exponent_samples < 0.9) m << ": part of the cost per texel does not grow with the nodes";
            m << ")";
          }
          m << ".";
        }
        if (f.fixed_s && f.ns_per_unit)
          m << " Affine: " << fmt("%.3f", *f.fixed_s) << " s + " << fmt("%.3g", *f.ns_per_unit)
            << " ns per texel and node (R² " << fmt("%.3f", f.r2_affine) << ").";
        m << " Time / (texels × nodes): " << fmt("%.3g", f.ns_per_unit_median) << " ns median, "
          << fmt("%.3g", f.ns_per_unit_min) << "–" << fmt("%.3g", f.ns_per_unit_max) << ".\n";
      };
      fit_line("Scattering kernel time", s);
      fit_line("Transmittance kernel time", t);
      fit_line("Bake wall time against the scattering texels × nodes", a.bake_wall);
      m << "\n";
    }
  }
  // 3. Knee.
  {
    m << "**3. The knee, and whether the defaults sit at it.** The knee of a curve of error against cost is the "
         "point farthest below the chord from its cheapest to its dearest point on log–log axes (Kneedle; none "
         "when no point is at least "
      << fmt("%.2f", kKneeThreshold) << " of the normalised range below it).\n\n";
    auto knee_line = [&](const char* what, const Knee& k, const std::string& x_unit, double x_scale, bool has_default) {
      m << "- " << what << ": ";
      if (k.curve.size() < 3) {
        m << "fewer than three points in this run.\n";
        return;
      }
      for (std::size_t i = 0; i < k.curve.size(); ++i) {
        const std::string id = k.curve[i].substr(k.curve[i].find(' ') + 1);
        m << (i ? ", " : "") << (k.found && i == k.index ? "**" : "") << id << " " << fmt("%.4g", k.x[i] * x_scale)
          << x_unit << " → " << pct(k.y[i]) << (k.found && i == k.index ? "**" : "");
      }
      if (k.slope) m << " (overall slope " << fmt("%.2f", *k.slope) << " on log–log axes)";
      if (!k.found) {
        m << ". **No knee**: the error falls at a nearly constant rate on log–log axes over this range (no point "
             "of diminishing returns";
        if (k.slope) m << "; doubling the cost multiplies the error by " << fmt("%.2f", std::pow(2.0, *k.slope));
        m << ")";
        if (has_default) m << "; the default is not set by a knee here";
        m << ".\n";
        return;
      }
      const std::string knee_id = k.curve[k.index].substr(k.curve[k.index].find(' ') + 1);
      m << ". Knee: **" << knee_id << "**";
      if (has_default)
        m << "; the default " << (knee_id == "default" ? "**sits at it**" : "**does not** sit at it");
      m << ".\n";
    };
    knee_line("Scattering table size (all four axes scaled; p99 against table MiB)", a.size_knee, " MiB",
              1.0 / (1024.0 * 1024.0), true);
    knee_line("Quadrature nodes per view ray (p99 against nodes)", a.samples_knee, "", 1.0, true);
    knee_line("Ray-march steps (p99 against ns per pixel)", a.raymarch_knee, " ns", 1.0, false);
    knee_line("Pareto front of all methods (p99 against ns per pixel)", a.front_knee, " ns", 1.0, true);
    m << "\n";
    if (def)
      m << "The default tables (" << def->config.label << "): " << thousands(def->ns_per_pixel) << " ns per pixel, "
        << mib(def->table_bytes) << " MiB, bake kernels " << fmt("%.3f", def->bake_kernel_s) << " s, sun-up median "
        << pct(def->errors.sun_up.median) << ", p99 " << pct(def->errors.sun_up.p99) << ", max "
        << pct(def->errors.sun_up.max) << "; twilight set p99 " << pct(def->twilight_errors.all_suns.p99) << ", max "
        << pct(def->twilight_errors.all_suns.max) << ".\n\n";
  }

  m << "![sky error against GPU cost, with the Pareto front](" << links.pareto_svg << ")\n\n";
  m << "![table error against table size](" << links.sizes_svg << ")\n\n";

  m << "### Every configuration\n\n";
  m << "Cost relative to the default tables with hardware filtering; `front`: on the Pareto front of p99 against "
       "cost. Max at: altitude, view zenith, sun zenith, azimuth from the sun.\n\n";
  m << "| method | configuration | MiB | bake kernels s | bake wall s | ns/pixel | cost | median | p99 | max | max at | "
       "all suns p99 | T p99 | T max (float in) | twilight p99 | twilight max | twilight T max (float in) | front |\n";
  m << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Result& r : results) {
    const bool on_front = std::find(a.pareto.begin(), a.pareto.end(), r.key()) != a.pareto.end();
    const bool is_def = r.config.id == "default";
    const std::string b = is_def ? "**" : "";
    std::string note = non_finite_note(r.errors);
    if (const std::string t = non_finite_note(r.twilight_errors); !t.empty())
      note += (note.empty() ? "" : "; ") + ("twilight set: " + t);
    m << "| " << r.method << " | " << b << "`" << r.config.id << "`" << b << " " << r.config.label
      << (note.empty() ? "" : " **" + note + "**") << " | "
      << (r.config.tables ? mib(r.table_bytes) : "—") << " | "
      << (r.config.tables ? fmt("%.3f", r.bake_kernel_s) : "—") << " | "
      << (r.config.tables ? fmt("%.3f", r.bake_wall_s) : "—") << " | " << thousands(r.ns_per_pixel) << " | "
      << (def && def->ns_per_pixel > 0 ? fmt("%.2f", r.ns_per_pixel / def->ns_per_pixel) : "—") << " | "
      << pct(r.errors.sun_up.median) << " | " << pct(r.errors.sun_up.p99) << " | " << pct(r.errors.sun_up.max) << " | "
      << geometry_words(r.errors.sun_up.max_at) << " | " << pct(r.errors.all_suns.p99) << " | "
      << fmt("%.1e", r.errors.transmittance.p99) << " | " << fmt("%.1e", r.errors.transmittance_at_float.max) << " | "
      << pct(r.twilight_errors.all_suns.p99) << " | " << pct(r.twilight_errors.all_suns.max) << " | "
      << fmt("%.1e", r.twilight_errors.transmittance_at_float.max) << " | " << (on_front ? "yes" : "") << " |\n";
  }
  m << "\n";
  return m.str();
}

std::string replace_generated_section(const std::string& document, const std::string& section) {
  return replace_section_between(document, section, kBeginMarker, kEndMarker);
}

std::string replace_section_between(const std::string& document, const std::string& section,
                                    const std::string& begin, const std::string& end) {
  const auto b = document.find(begin);
  const auto e = document.find(end);
  if (b == std::string::npos || e == std::string::npos)
    throw std::invalid_argument(std::string("has no '") + (b == std::string::npos ? begin : end) +
                                "' line; add both markers, '" + begin + "' then '" + end +
                                "', each on its own line where the generated section goes");
  if (document.find(begin, b + 1) != std::string::npos || document.find(end, e + 1) != std::string::npos)
    throw std::invalid_argument("has a '" + begin + "' or '" + end + "' marker more than once; keep one '" + begin + "' and one '" + end +
                                "'");
  if (e < b) throw std::invalid_argument("has '" + end + "' before '" + begin + "'");
  const auto after_begin = document.find('\n', b);
  if (after_begin == std::string::npos || after_begin > e)
    throw std::invalid_argument("needs '" + begin + "' and '" + end + "' on separate lines");
  const auto end_line = document.rfind('\n', e);
  const std::string body = section.empty() || section.back() == '\n' ? section : section + "\n";
  return document.substr(0, after_begin + 1) + "\n" + body + document.substr(end_line + 1);
}

}  // namespace skylut::bench
