#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <cstdint>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.hpp"
#include "io/instron.hpp"

using namespace graincal;

namespace {

const std::filesystem::path data_dir = std::filesystem::path(GRAINCAL_TEST_DATA) / "instron";

std::string file(const std::string& name) { return (data_dir / name).string(); }

// The ConfigError message read_instron_csv throws for `name`, or "" if it does not throw.
std::string error_of(const std::string& name) {
  try {
    read_instron_csv(data_dir / name);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

void expect_curve(const Curve& curve, const std::vector<double>& time_s,
                  const std::vector<double>& displacement_m, const std::vector<double>& force_n) {
  ASSERT_EQ(curve.time_s.size(), time_s.size());
  ASSERT_EQ(curve.size(), displacement_m.size());
  ASSERT_EQ(curve.force_n.size(), force_n.size());
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    EXPECT_NEAR(curve.time_s[i], time_s[i], 1e-12) << "row " << i;
    EXPECT_NEAR(curve.displacement_m[i], displacement_m[i], 1e-12) << "row " << i;
    EXPECT_NEAR(curve.force_n[i], force_n[i], 1e-9) << "row " << i;
  }
}

// A constant curve of `duration_s`: enough samples for tight noise statistics.
Curve constant_curve(double duration_s, double displacement_m, double force_n) {
  return Curve{{0.0, duration_s}, {displacement_m, displacement_m}, {force_n, force_n}};
}

struct Stats {
  double mean = 0;
  double std = 0;
};

Stats stats_of(const std::vector<double>& values) {
  double sum = 0, sum_sq = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  for (double v : values) sum_sq += (v - mean) * (v - mean);
  return {mean, std::sqrt(sum_sq / static_cast<double>(values.size() - 1))};
}

}  // namespace

// ---- Reading

TEST(InstronRead, CommaFileWithQuotedHeaderAndBlankTrailingLines) {
  const InstronData data = read_instron_csv(data_dir / "basic.csv");
  EXPECT_EQ(data.path, data_dir / "basic.csv");
  const HeaderLines header{{"Sample", "S1"},
                           {"Test date", "2024-03-05"},
                           {"Method", "Oedometer 785 N"},
                           {"Note", "value, with comma"}};
  EXPECT_EQ(data.header, header);
  expect_curve(data.curve, {0, 0.002, 0.004}, {0, 0.01e-3, 0.025e-3}, {0, 1.5, 4.25});
  EXPECT_FALSE(data.synthetic);
}

TEST(InstronRead, SemicolonDecimalCommaBomCrlf) {
  const InstronData data = read_instron_csv(data_dir / "semicolon_decimal_comma.csv");
  // The BOM must not end up in the first key, nor CR in the last value.
  const HeaderLines header{{"Sample", "S2"}, {"Test date", "05.03.2024"}};
  EXPECT_EQ(data.header, header);
  expect_curve(data.curve, {0, 0.002, 0.004}, {0, 0.010e-3, 0.030e-3}, {0, 1.25, 3.5});
}

TEST(InstronRead, TabDelimitedWithLowerCaseAliases) {
  const InstronData data = read_instron_csv(data_dir / "tab.csv");
  EXPECT_EQ(data.header, (HeaderLines{{"Sample", "S3"}}));
  expect_curve(data.curve, {0, 0.5, 1.0}, {0, 0.1e-3, 0.2e-3}, {0, 10, 20.5});
}

TEST(InstronRead, KilonewtonsAndMetresConvertToSi) {
  const InstronData data = read_instron_csv(data_dir / "kilonewton.csv");
  expect_curve(data.curve, {0, 1, 2}, {0, 0.001, 0.002}, {0, 500, 785});
}

TEST(InstronRead, InchesAndPoundForceConvertToSi) {
  const InstronData data = read_instron_csv(data_dir / "imperial.csv");
  expect_curve(data.curve, {0, 1}, {0, 0.0254}, {0, 4.4482216152605});
}

TEST(InstronRead, SeparateUnitsRowAndUnreadColumn) {
  // Load is the 4th column after Strain; its unit (kN) comes from the units row.
  const InstronData data = read_instron_csv(data_dir / "units_row.csv");
  expect_curve(data.curve, {0, 1, 2}, {0, 0.5e-3, 1.0e-3}, {0, 100, 200});
}

TEST(InstronRead, NegativeCompressionIsFlippedPositive) {
  // Three of four loads are negative: both columns flip, the positive pre-contact reading too.
  const InstronData data = read_instron_csv(data_dir / "negative_compression.csv");
  expect_curve(data.curve, {0, 1, 2, 3}, {0, 0.1e-3, 0.2e-3, 0.3e-3}, {-0.2, 5, 12, 30});
}

TEST(InstronRead, LoadAndTravelTakeTheirSignsEachOnItsOwn) {
  // A negative load beside a positive "Compressive extension": only the load flips.
  const InstronData data = read_instron_csv(data_dir / "negative_load_positive_extension.csv");
  expect_curve(data.curve, {0, 1, 2, 3}, {0, 0.1e-3, 0.2e-3, 0.3e-3}, {-0.2, 5, 12, 30});
}

TEST(InstronRead, ColumnsFoundByAWordOfTheirNames) {
  // testXpert-style names in daN and seconds as "sec"; a "Load rate" column before the force and
  // a results line naming "Maximum load" and "Extension at break" above the names are not read
  // as columns; "1.234,5" daN groups its thousands.
  const InstronData data = read_instron_csv(data_dir / "testxpert_words.csv");
  expect_curve(data.curve, {0, 0.5, 1}, {0, 0.125e-3, 0.25e-3}, {0, 15, 12345});
  EXPECT_EQ(data.header.size(), 3u);
}

TEST(InstronRead, DigitGroupsOfThreeAreRead) {
  // Quoted "1,234.5" in a comma file; a tab file with decimal commas grouping by a space, a
  // no-break space and a narrow no-break space, in minutes, Greek-mu micrometres and kgf.
  expect_curve(read_instron_csv(data_dir / "grouped_comma.csv").curve, {0, 1000.5, 2000}, {0, 0.000254, 0.000508},
               {0, 1234.5 * 4.4482216152605, 12345 * 4.4482216152605});
  expect_curve(read_instron_csv(data_dir / "grouped_tab_micro_kgf.csv").curve, {0, 30, 60}, {0, 1.2505e-3, 2.5e-3},
               {0, 1000.25 * 9.80665, 2000 * 9.80665});
}

TEST(InstronRead, PositiveCompressionIsKept) {
  const InstronData data = read_instron_csv(data_dir / "kilonewton.csv");
  EXPECT_GT(data.curve.force_n.back(), 0);
  EXPECT_GT(data.curve.displacement_m.back(), 0);
}

TEST(InstronRead, SyntheticFromKeyOrNote) {
  EXPECT_TRUE(read_instron_csv(data_dir / "synthetic_key.csv").synthetic);
  EXPECT_TRUE(read_instron_csv(data_dir / "synthetic_note.csv").synthetic);
  EXPECT_FALSE(read_instron_csv(data_dir / "synthetic_no.csv").synthetic);
}

// ---- Errors: exact messages, "<file>[:<line>][: field '<column>']: <problem>"

struct ErrorCase {
  const char* name;    // test name
  const char* file;    // under tests/data/instron
  const char* suffix;  // the message after the file's path
};

class InstronReadError : public testing::TestWithParam<ErrorCase> {};

TEST_P(InstronReadError, ExactMessage) {
  EXPECT_EQ(error_of(GetParam().file), file(GetParam().file) + GetParam().suffix);
}

INSTANTIATE_TEST_SUITE_P(
    Classes, InstronReadError,
    testing::Values(
        ErrorCase{"FileNotFound", "missing.csv", ": file not found"},
        ErrorCase{"EmptyFile", "error_empty.csv", ": file is empty"},
        ErrorCase{"NoColumnNameLine", "error_no_column_line.csv",
                  ": no column-name line with Time, Extension and Load columns"},
        ErrorCase{"NoLoadColumn", "error_no_load.csv", ":2: no Load column"},
        ErrorCase{"UnknownUnitInName", "error_unknown_unit.csv",
                  ":2: field 'Load (furlong)': unknown unit 'furlong'"},
        // A unit from the units row is blamed on that row's line.
        ErrorCase{"UnknownUnitInUnitsRow", "error_unknown_unit_row.csv",
                  ":3: field 'Load': unknown unit 'stone'"},
        // m is milli and M mega: a unit matched but for its prefix's case is no guess.
        ErrorCase{"PrefixCase", "error_prefix_case.csv",
                  ":2: field 'Load (MN)': unit 'MN' is 'mN' only with its prefix's case changed (m is milli, M mega): "
                  "write the unit the column holds"},
        ErrorCase{"AllCapsMillimetres", "error_all_caps_millimetres.csv",
                  ":2: field 'EXTENSION (MM)': unit 'MM' is 'mm' only with its prefix's case changed (m is milli, M "
                  "mega): write the unit the column holds"},
        ErrorCase{"NoUnit", "error_no_unit.csv", ":2: field 'Load': no unit given"},
        ErrorCase{"NotANumber", "error_not_a_number.csv",
                  ":5: field 'Load (N)': cannot read 'abc' as a number"},
        ErrorCase{"ShortRow", "error_short_row.csv",
                  ":4: field 'Load (N)': missing (row has 2 of 3 fields)"},
        ErrorCase{"FewerThanTwoRows", "error_one_row.csv",
                  ": needs at least 2 data rows, found 1"},
        ErrorCase{"NaN", "error_nan.csv", ":4: field 'Extension (mm)': value 'nan' is not finite"},
        ErrorCase{"Inf", "error_inf.csv", ":4: field 'Load (N)': value '-inf' is not finite"},
        ErrorCase{"TimeBackwards", "error_time_backwards.csv",
                  ":5: field 'Time (s)': time goes backwards (0.001 s after 0.002 s on line 4)"},
        ErrorCase{"TimeBelowZero", "error_time_negative.csv", ":3: field 'Time (s)': time starts below zero (-0.1 s)"},
        ErrorCase{"MixedDecimals", "error_mixed_decimals.csv",
                  ":4: field 'Time (s)': mixes a decimal point (line 4) and a decimal comma (line 3) in one column"},
        // "1.234,5" writes a decimal comma after "12.5" wrote a point.
        ErrorCase{"MixedGroupedDecimals", "error_mixed_grouped_decimals.csv",
                  ":4: field 'Load (N)': mixes a decimal point (line 3) and a decimal comma (line 4) in one column"}),
    [](const testing::TestParamInfo<ErrorCase>& param) { return std::string(param.param.name); });

// ---- Writing

TEST(InstronWrite, RoundTripKeepsCurveAndHeader) {
  const Curve curve{{0, 0.002, 0.004, 1.23456789},
                    {0, 1.23456789e-5, 3.5e-4, 0.0123456789},
                    {0, 0.123456789, 785.123456, 12345.6789}};
  const HeaderLines header{{"Sample", "round \"trip\""}, {"Synthetic", "true"}};
  const auto path = std::filesystem::temp_directory_path() / "graincal_instron_roundtrip.csv";
  write_instron_csv(path, curve, header);
  const InstronData data = read_instron_csv(path);
  std::filesystem::remove(path);

  EXPECT_EQ(data.header, header);
  EXPECT_TRUE(data.synthetic);
  ASSERT_EQ(data.curve.size(), curve.size());
  // 9 significant digits are printed: agreement to a relative 1e-8 (plus zero exactly).
  for (std::size_t i = 0; i < curve.size(); ++i) {
    EXPECT_NEAR(data.curve.time_s[i], curve.time_s[i], 1e-8 * std::abs(curve.time_s[i]));
    EXPECT_NEAR(data.curve.displacement_m[i], curve.displacement_m[i],
                1e-8 * std::abs(curve.displacement_m[i]));
    EXPECT_NEAR(data.curve.force_n[i], curve.force_n[i], 1e-8 * std::abs(curve.force_n[i]));
  }
}

TEST(InstronWrite, UnwritablePathThrowsConfigError) {
  const auto path = data_dir / "no_such_dir" / "x.csv";
  try {
    write_instron_csv(path, constant_curve(1, 0, 1), {});
    FAIL() << "no throw";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()), path.string() + ": cannot write file");
  }
}

// ---- Noise

TEST(AddInstronNoise, ResamplesLinearlyOntoUniformGrid) {
  // Irregular input times; with zero noise the output is the linear interpolant at 10 Hz.
  const Curve clean{{0.0, 0.05, 0.3}, {0.0, 1e-3, 2e-3}, {0.0, 10.0, 60.0}};
  const Curve out = add_instron_noise(clean, InstronNoise{0, 0, 10}, 1);
  expect_curve(out, {0, 0.1, 0.2, 0.3}, {0, 1.2e-3, 1.6e-3, 2e-3}, {0, 20, 40, 60});
}

TEST(AddInstronNoise, LoadAndPositionNoiseStatistics) {
  // 40 s at 500 Hz: N = 20001 samples. The sample std of N normals has a relative standard
  // error of about 1/sqrt(2N) = 0.5 %, so the 5 % tolerance is ~10 standard errors: it fails
  // only if the sigma is wrong, not by chance. For a uniform the relative error of the std is
  // sqrt(0.8/(4N)) = 0.3 %, so 5 % is equally safe there.
  const double force_n = 785, displacement_m = 5e-3;
  const Curve out = add_instron_noise(constant_curve(40, displacement_m, force_n), {}, 42);
  ASSERT_EQ(out.size(), 20001u);

  const Stats load = stats_of(out.force_n);
  const double load_sigma = 0.005 * force_n;
  EXPECT_NEAR(load.std, load_sigma, 0.05 * load_sigma);
  EXPECT_NEAR(load.mean, force_n, 5 * load_sigma / std::sqrt(20001.0));  // 5 standard errors

  const Stats position = stats_of(out.displacement_m);
  const double position_sigma = 0.02e-3 / std::sqrt(3.0);
  EXPECT_NEAR(position.std, position_sigma, 0.05 * position_sigma);
  for (double d : out.displacement_m) ASSERT_LE(std::abs(d - displacement_m), 0.02e-3);
}

TEST(AddInstronNoise, DeterministicForASeed) {
  const Curve clean = constant_curve(1, 1e-3, 100);
  const Curve a = add_instron_noise(clean, {}, 7);
  const Curve b = add_instron_noise(clean, {}, 7);
  const Curve c = add_instron_noise(clean, {}, 8);
  EXPECT_EQ(a.force_n, b.force_n);
  EXPECT_EQ(a.displacement_m, b.displacement_m);
  EXPECT_NE(a.force_n, c.force_n);
}

TEST(AddInstronNoise, RejectsDecreasingTime) {
  const Curve clean{{0, 2, 1}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_THROW(add_instron_noise(clean, {}, 1), std::invalid_argument);
}

// A UTF-16 export (Windows), with a byte-order mark or without one: read as its UTF-8 text.
TEST(InstronRead, Utf16ExportsReadAsTheirText) {
  const std::string text = "\"Sample\",\"S1 \xC2\xB5m\"\r\n\"Time (s)\",\"Extension (mm)\",\"Load (N)\"\r\n0,0,0\r\n"
                           "0.002,0.01,1.5\r\n0.004,0.025,4.25\r\n";
  // UTF-16 code units of the (ASCII plus one two-byte) text above.
  std::vector<std::uint16_t> units;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0xC2) {
      units.push_back(static_cast<std::uint16_t>(((c & 0x1F) << 6) | (static_cast<unsigned char>(text[i + 1]) & 0x3F)));
      ++i;
    } else {
      units.push_back(c);
    }
  }
  const auto write = [&](const std::string& name, bool little, bool bom) {
    const auto path = std::filesystem::temp_directory_path() / name;
    std::ofstream out(path, std::ios::binary);
    std::vector<std::uint16_t> all = units;
    if (bom) all.insert(all.begin(), 0xFEFF);
    for (std::uint16_t u : all) {
      const char lo = static_cast<char>(u & 0xFF), hi = static_cast<char>(u >> 8);
      out.put(little ? lo : hi);
      out.put(little ? hi : lo);
    }
    return path;
  };
  for (const auto& [name, little, bom] : {std::tuple{"graincal_utf16le_bom.csv", true, true},
                                          std::tuple{"graincal_utf16be_bom.csv", false, true},
                                          std::tuple{"graincal_utf16le.csv", true, false}}) {
    const InstronData data = read_instron_csv(write(name, little, bom));
    expect_curve(data.curve, {0, 0.002, 0.004}, {0, 1e-5, 2.5e-5}, {0, 1.5, 4.25});
    ASSERT_EQ(data.header.size(), 1u) << name;
    EXPECT_EQ(data.header[0].second, "S1 \xC2\xB5m") << name;
  }
}

// ---- A lot's exports

TEST(LotExportFiles, AFolderStandsForItsCsvFilesInNaturalOrder) {
  const auto dir = std::filesystem::temp_directory_path() / "graincal_lot_exports";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "sub.csv");  // a folder, not an export
  for (const char* name : {"Specimen_RawData_10.csv", "Specimen_RawData_2.csv", "specimen_rawdata_1.CSV", "notes.txt"})
    std::ofstream(dir / name) << "x\n";
  const auto single = data_dir / "basic.csv";
  const std::vector<std::filesystem::path> files = lot_export_files({single, dir});
  const std::vector<std::filesystem::path> expected{single, dir / "specimen_rawdata_1.CSV", dir / "Specimen_RawData_2.csv",
                                                    dir / "Specimen_RawData_10.csv"};
  EXPECT_EQ(files, expected);
  std::filesystem::remove_all(dir / "sub.csv");
  for (const char* name : {"Specimen_RawData_10.csv", "Specimen_RawData_2.csv", "specimen_rawdata_1.CSV"})
    std::filesystem::remove(dir / name);
  try {
    lot_export_files({dir});
    ADD_FAILURE() << "a folder without exports was accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()), dir.string() + ": holds no .csv file");
  }
}
