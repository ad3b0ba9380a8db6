#include "report/dryer_plots.hpp"

#include <fmt/format.h>

#include "report/plot.hpp"

namespace graincal {
namespace fs = std::filesystem;

std::vector<fs::path> plot_dryer_sweep(const DryerSweep& s) {
  const fs::path dir = s.job.run_dir, table = dir / "sweep_table.csv";
  std::vector<fs::path> made;
  const std::string csv = gnuplot_quote(table.string());
  // sweep_table.csv: 1 wall friction, 2 particle friction, 3 ok, 5 mass flow kg/s, 10 dead-zone
  // fraction, 15 transit CV; rows of other particle frictions and failed rows are 1/0.
  const auto lines = [&](const std::string& column) {
    std::string out = "plot ";
    for (std::size_t k = 0; k < s.job.particle_frictions.size(); ++k) {
      const double mu = s.job.particle_frictions[k];
      out += fmt::format("{}{} every ::1 using 1:(($2=={:.17g} && $3==1) ? {} : 1/0) with linespoints lt {} lw 2 pt 7 title {}",
                         k ? ", " : "", csv, mu, column, k + 1, gnuplot_quote(fmt::format("particle friction {:g}", mu)));
    }
    return out + "\n";
  };
  const DryerChannel& ch = s.job.base.channel;
  const std::string title = fmt::format("{}: dryer channel {:g} mm wide, {} baffles at {:g} deg", s.job.name, 1e3 * ch.width_m,
                                        ch.baffle_count, ch.baffle_angle_deg);
  const auto draw = [&](const std::string& stem, const std::string& ylabel, const std::string& column, const char* key) {
    draw_gnuplot_png(dir, stem,
                     gnuplot_csv_png_header(dir / (stem + ".png"), "900,650") +
                         fmt::format("set title {}\nset xlabel 'wall friction'\nset ylabel {}\nset key {}\nset yrange [0:*]\n",
                                     gnuplot_quote(title), gnuplot_quote(ylabel), key) +
                         lines(column),
                     made);
  };
  draw("dryer_mass_flow", "mass flow, g/s", "1000*$5", "bottom right");
  draw("dryer_dead_zones", "dead-zone fraction of the grains, %", "100*$10", "bottom right");
  draw("dryer_transit_spread", "transit time: coefficient of variation", "$15", "bottom right");
  // fields/<case>.csv: 1 x, 2 z, 3 v_x, 4 v_z, 5 solid fraction; empty bins drawn blank.
  for (const DryerCase& c : s.cases) {
    if (!c.run.ok) continue;
    const fs::path field = dir / "fields" / (c.name() + ".csv");
    const double arrow = 0.5 * c.result.field.bin_x_m * 1e3 / std::max(1e-9, c.result.mean_grain_speed_m_s);
    std::string baffles;
    for (std::size_t k = 0; k < ch.baffle_count; ++k)
      baffles += fmt::format("set arrow from 0,{:.6g} to {:.6g},{:.6g} nohead front lw 4 lc rgb 'black'\n", 1e3 * ch.baffle_root_z_m(k),
                             1e3 * ch.baffle_tip_x_m(), 1e3 * ch.baffle_tip_z_m(k));
    draw_gnuplot_png(
        dir / "fields", c.name(),
        gnuplot_csv_png_header(dir / "fields" / (c.name() + ".png"), "520,900") +
            baffles +
            fmt::format("set title {}\nset xlabel 'x, mm (steel wall at 0)'\nset ylabel 'z, mm'\nset size ratio -1\n"
                        "set xrange [0:{w:.6g}]\nset yrange [0:{h:.6g}]\nset cblabel 'speed, m/s'\nset palette rgb 33,13,10\n"
                        "plot {f} every ::1 using (1000*$1):(1000*$2):($5 > 0.02 ? sqrt($3**2 + $4**2) : 1/0) with image notitle, "
                        "{f} every ::1 using (1000*$1):(1000*$2):($5 > 0.02 ? {a}*$3 : 1/0):({a}*$4) with vectors lc rgb 'white' notitle\n",
                        gnuplot_quote(fmt::format("wall friction {:g}, particle friction {:g}: {:.1f} g/s", c.grain_wall_friction,
                                                  c.particle_friction, 1e3 * c.result.mass_flow_kg_s)),
                        fmt::arg("f", gnuplot_quote(field.string())), fmt::arg("a", arrow), fmt::arg("w", 1e3 * ch.width_m),
                        fmt::arg("h", 1e3 * ch.height_m())),
        made);
  }
  return made;
}

}  // namespace graincal
