#pragma once
// Force-displacement plots through gnuplot, drawn from CSV files (never from memory only).
#include <filesystem>
#include <string>
#include <vector>

#include "core/curve.hpp"

namespace graincal {

struct PlotSeries {
  std::filesystem::path csv;  // columns: displacement_m,force_n (header line first)
  std::string title;
  std::string style;          // gnuplot "with" clause, e.g. "lines lw 2"
};

struct PlotSpec {
  std::string title;
  std::filesystem::path png_path;
  std::vector<PlotSeries> series;
};

// Loading and unloading one after the other, in mm-free SI columns.
void write_branches_csv(const std::filesystem::path& path, const Branches& branches);

// Writes <png>.gp beside the PNG and runs gnuplot; returns false if gnuplot is missing or fails.
bool plot_force_displacement(const PlotSpec& spec);

// Runs gnuplot on a script that writes `png`; its output goes to <png>.log. False if gnuplot
// is missing or fails or no PNG appeared.
bool run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& png);

// The start of a script that draws a PNG of size "w,h" from comma-separated files, with a grid.
std::string gnuplot_csv_png_header(const std::filesystem::path& png, const std::string& size);

// Writes <dir>/<stem>.gp and runs it (it must draw <dir>/<stem>.png); the PNG is appended to
// `made` when it appeared.
void draw_gnuplot_png(const std::filesystem::path& dir, const std::string& stem, const std::string& script,
                      std::vector<std::filesystem::path>& made);

// Escapes a title for a gnuplot string literal.
std::string gnuplot_quote(const std::string& text);

}  // namespace graincal
