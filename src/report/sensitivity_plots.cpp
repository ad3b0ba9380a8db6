#include "report/sensitivity_plots.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>

#include <fmt/format.h>

#include "report/plot.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

std::string file_name(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  return out;
}

// A gnuplot script with the common header; `body` sets labels and draws from `data`.
struct Plot {
  fs::path png, data;
  std::ofstream script;
  Plot(const fs::path& dir, const std::string& stem, const std::string& title)
      : png(dir / (stem + ".png")), data(dir / (stem + ".dat")), script(dir / (stem + ".gp")) {
    script << "set terminal pngcairo size 900,650 noenhanced\n";
    script << "set output " << gnuplot_quote(png.string()) << "\n";
    script << "set title " << gnuplot_quote(title) << "\nset grid\n";
  }
  std::string d() const { return gnuplot_quote(data.string()); }
};

int run_script(Plot& p) {
  const fs::path gp = p.png.parent_path() / (p.png.stem().string() + ".gp");
  p.script.close();
  return run_gnuplot(gp, p.png) ? 1 : 0;
}

// Bars per parameter of one or two series; columns of the data: name, value[, low, high]...
void bar_script(Plot& p, std::size_t bars, const std::vector<std::string>& titles, bool with_intervals) {
  const double width = 0.8 / static_cast<double>(titles.size());
  p.script << "set style fill solid 0.6 border -1\nset key top right\nset xzeroaxis\n"
           << fmt::format("set xrange [-0.6:{}]\n", static_cast<double>(bars) - 0.4);
  p.script << "plot ";
  for (std::size_t s = 0; s < titles.size(); ++s) {
    const double offset = (static_cast<double>(s) - 0.5 * static_cast<double>(titles.size() - 1)) * width;
    const std::size_t col = with_intervals ? 2 + 3 * s : 2 + s;
    p.script << (s ? ", " : "") << p.d() << fmt::format(" using ($0{:+.3f}):{}:({:.3f}) with boxes title ", offset, col, width)
             << gnuplot_quote(titles[s]);
    if (with_intervals)
      p.script << ", " << p.d()
               << fmt::format(" using ($0{:+.3f}):{}:{}:{} with yerrorbars lc rgb 'black' pt 0 notitle", offset, col, col + 1,
                              col + 2);
  }
  p.script << ", " << p.d() << " using 0:(0):xtic(1) with points ps 0 notitle\n";
}

double axis_value(double x, Scale scale) { return scale == Scale::log ? std::log10(x) : x; }
std::string axis_label(const std::string& name, Scale scale) { return scale == Scale::log ? "log10 " + name : name; }

// Half the smallest spacing between distinct values: the half-width of a heat-map cell.
double half_cell(const std::vector<double>& values) {
  const std::set<double> distinct(values.begin(), values.end());
  if (distinct.size() < 2) return 0.5;
  double spacing = INFINITY;
  for (auto it = std::next(distinct.begin()); it != distinct.end(); ++it)
    spacing = std::min(spacing, *it - *std::prev(it));
  return std::isfinite(spacing) ? 0.5 * spacing : 0.5;
}

}  // namespace

int plot_sensitivity(const SensitivityReport& r, const fs::path& dir) {
  fs::create_directories(dir);
  int made = 0;
  const std::size_t k = r.parameters.size();
  for (std::size_t j = 0; j < r.columns.size(); ++j) {
    const std::string column = r.columns[j].name;
    const std::string kind = to_string(r.columns[j].kind);
    if (r.morris) {
      Plot p(dir, "morris_" + file_name(column), fmt::format("Morris elementary effects: {} ({})", column, kind));
      std::ofstream data(p.data);
      for (std::size_t i = 0; i < k; ++i)
        data << fmt::format("\"{}\" {} {}\n", r.parameters[i], r.morris->mu_star[i][j], r.morris->sigma[i][j]);
      p.script << "set xlabel 'mu* (change per unit-box range)'\nset ylabel 'sigma'\nset key off\n"
               << "set xrange [0:*]\nset yrange [0:*]\n"
               << "plot " << p.d() << " using 2:3 with points pt 7 ps 1.5, " << p.d()
               << " using 2:3:1 with labels offset 1,1 left\n";
      data.close();
      made += run_script(p);
    }
    if (r.sobol) {
      Plot p(dir, "sobol_" + file_name(column), fmt::format("Sobol indices with 95 % bootstrap intervals: {} ({})", column, kind));
      std::ofstream data(p.data);
      const SobolIndices& s = r.sobol->per_observable[j];
      for (std::size_t i = 0; i < k; ++i)
        data << fmt::format("\"{}\" {} {} {} {} {} {}\n", r.parameters[i], s.first_order[i], s.first_order_ci[i].low,
                            s.first_order_ci[i].high, s.total[i], s.total_ci[i].low, s.total_ci[i].high);
      data.close();
      p.script << "set ylabel 'index'\n";
      bar_script(p, k, {"first order S_i", "total S_Ti"}, true);
      made += run_script(p);
    }
    if (r.oat) {
      Plot p(dir, "oat_" + file_name(column), fmt::format("One-at-a-time sensitivity: {} ({})", column, kind));
      std::ofstream data(p.data);
      for (std::size_t i = 0; i < k; ++i) data << fmt::format("\"{}\" {}\n", r.parameters[i], r.oat->relative[i][j]);
      data.close();
      p.script << "set ylabel 'relative change per bounds range'\n";
      bar_script(p, k, {"(dy/du)/y"}, false);
      made += run_script(p);
    }
    if (r.grid && k == 2) {
      Plot p(dir, "grid_" + file_name(column), fmt::format("Sweep: {} ({})", column, kind));
      std::ofstream data(p.data);
      std::vector<double> xs, ys;
      for (const auto& pt : r.points) {
        xs.push_back(axis_value(pt.physical[0], r.scales[0]));
        ys.push_back(axis_value(pt.physical[1], r.scales[1]));
      }
      const double dx = half_cell(xs), dy = half_cell(ys);
      for (std::size_t n = 0; n < r.points.size(); ++n)
        data << fmt::format("{} {} {}\n", xs[n], ys[n], r.points[n].mean[j]);
      data.close();
      p.script << "set xlabel " << gnuplot_quote(axis_label(r.parameters[0], r.scales[0])) << "\n"
               << "set ylabel " << gnuplot_quote(axis_label(r.parameters[1], r.scales[1])) << "\n"
               << "set cblabel " << gnuplot_quote(column) << "\nset key off\nset palette rgb 33,13,10\n"
               << "set style fill solid 1.0 noborder\n"
               << "plot " << p.d() << fmt::format(" using 1:2:({0}):({1}):3 with boxxyerror fc palette, ", dx, dy)
               << p.d() << " using 1:2:(sprintf('%.3g', $3)) with labels font ',8'\n";
      made += run_script(p);
    }
  }
  for (const auto& profile : r.profiles) {
    Plot p(dir, "profile_" + file_name(profile.parameter), "Profile likelihood: " + profile.parameter);
    std::ofstream data(p.data);
    for (std::size_t n = 0; n < profile.chi2.size(); ++n) data << fmt::format("{} {}\n", profile.grid_physical[n], profile.chi2[n]);
    data.close();
    const std::size_t i = static_cast<std::size_t>(std::find(r.parameters.begin(), r.parameters.end(), profile.parameter) -
                                                   r.parameters.begin());
    if (i < r.scales.size() && r.scales[i] == Scale::log) p.script << "set logscale x\n";
    p.script << "set xlabel " << gnuplot_quote(profile.parameter) << "\nset ylabel 'chi^2'\n"
             << fmt::format("plot {} using 1:2 with linespoints pt 7 title 'profile', {} with lines dt 2 title "
                            "'min + 3.84 (95 %)'\n",
                            p.d(), profile.profile.threshold);
    made += run_script(p);
  }
  return made;
}

}  // namespace graincal
