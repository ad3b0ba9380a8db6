#include "report/plot.hpp"

#include <fstream>

#include <fmt/format.h>

#include "core/text_file.hpp"
#include "runner/process.hpp"

namespace graincal {
namespace fs = std::filesystem;

void write_branches_csv(const fs::path& path, const Branches& b) {
  std::ofstream out(path);
  out << "displacement_m,force_n,branch\n";
  for (std::size_t k = 0; k < b.loading.size(); ++k)
    out << fmt::format("{:.9g},{:.9g},loading\n", b.loading.displacement_m[k], b.loading.force_n[k]);
  for (std::size_t k = 0; k < b.unloading.size(); ++k)
    out << fmt::format("{:.9g},{:.9g},unloading\n", b.unloading.displacement_m[k], b.unloading.force_n[k]);
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

bool plot_force_displacement(const PlotSpec& spec) {
  const fs::path script = spec.png_path.string() + ".gp";
  {
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 1000,700 noenhanced\n";
    gp << "set output " << gnuplot_quote(spec.png_path.string()) << "\n";
    gp << "set datafile separator ','\n";
    gp << "set key top left\nset grid\n";
    gp << "set title " << gnuplot_quote(spec.title) << "\n";
    gp << "set xlabel 'piston displacement from preload (mm)'\nset ylabel 'piston force (N)'\n";
    gp << "plot ";
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
      const auto& s = spec.series[k];
      gp << (k ? ", \\\n     " : "") << gnuplot_quote(s.csv.string()) << " skip 1 using ($1*1000):2 with " << s.style
         << " title " << gnuplot_quote(s.title);
    }
    gp << "\n";
  }
  return run_gnuplot(script, spec.png_path);
}

std::string gnuplot_csv_png_header(const fs::path& png, const std::string& size) {
  return fmt::format("set terminal pngcairo size {} noenhanced\nset output {}\nset datafile separator ','\nset grid\n", size,
                     gnuplot_quote(png.string()));
}

void draw_gnuplot_png(const fs::path& dir, const std::string& stem, const std::string& script, std::vector<fs::path>& made) {
  const fs::path png = dir / (stem + ".png"), gp = dir / (stem + ".gp");
  write_text_file(gp, script);
  if (run_gnuplot(gp, png)) made.push_back(png);
}

bool run_gnuplot(const fs::path& script, const fs::path& png) {
  ProcessSpec process{{"gnuplot", script.string()}, fs::current_path(), png.string() + ".log", 60, {}};
  const ProcessOutcome outcome = run_process(process);
  return outcome.exit_code == 0 && fs::exists(png);
}

}  // namespace graincal
