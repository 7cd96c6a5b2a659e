// Bad input is an input_error naming file, line and column; good input is read faithfully.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/effects.hpp>
#include <sectan/diagnosis/model/model.hpp>

#include <string>

using namespace sectan::diagnosis;

namespace {

std::string rows(const std::string& run, int n, double t0 = 0) {
    std::string s;
    for (int i = 0; i < n; ++i)
        s += run + "," + std::to_string(t0 + i) + ",1000," + std::to_string(5.0 + 0.01 * i) + "\n";
    return s;
}

std::string csv_error(const std::string& text) {
    return input_error_of([&] { (void)parse_trial_csv(text, "f.csv"); });
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace

TEST_CASE("a well-formed file is read run by run with its channels") {
    std::string text = "run,t,thrust,speed,heading,wind,rudder\n";
    for (int i = 0; i < 12; ++i) {
        text += "a," + std::to_string(i) + ",1e5,5.5,10,2," + std::to_string(i) + "\n";
        text += "b," + std::to_string(0.5 * i) + ",2e5,6.5,190,-2,0\n";
    }
    const auto d = parse_trial_csv(text, "f.csv");
    REQUIRE(d.runs.size() == 2);
    CHECK(d.runs[0].label == "a");
    CHECK(d.runs[1].label == "b");
    CHECK(d.runs[0].size() == 12);
    CHECK(d.has_heading);
    CHECK(d.has_wind);
    REQUIRE(d.channel_names == std::vector<std::string>{"rudder"});
    CHECK(d.runs[0].channels.at("rudder")[11] == 11.0);
    CHECK(d.runs[1].t[3] == 1.5);
    CHECK(d.runs[1].thrust[0] == 2e5);
    CHECK(d.runs[1].heading[0] == 190.0);
    CHECK(d.samples() == 24);
}

TEST_CASE("empty file and missing columns") {
    CHECK(has(csv_error(""), "f.csv:1:1: empty file"));
    CHECK(has(csv_error("\n\n"), "empty file"));
    CHECK(has(csv_error("run,t,thrust\n" + rows("a", 12)), "f.csv:1:1: missing required column 'speed'"));
    CHECK(has(csv_error("run,t,thrust,speed\n"), "no data rows"));
    CHECK(has(csv_error("run,t,thrust,speed,t\n"), "duplicate column 't'"));
}

TEST_CASE("non-numeric and non-finite cells name line and column") {
    const std::string head = "run,t,thrust,speed\n";
    std::string body = rows("a", 12);
    CHECK(has(csv_error(head + "a,0,1000,fast\n" + body), "f.csv:2:10: column 'speed': 'fast' is not a finite number"));
    CHECK(has(csv_error(head + body + "a,20,nan,5\n"), "f.csv:14:6: column 'thrust'"));
    CHECK(has(csv_error(head + body + "a,20,1000,inf\n"), "f.csv:14:"));
    CHECK(has(csv_error(head + body + "a,20,1000,1e999\n"), "not a finite number"));
    CHECK(has(csv_error(head + body + "a,20,1000\n"), "f.csv:14:"));
    CHECK(has(csv_error(head + body + "a,20,1000\n"), "expected 4 cells, found 3"));
    CHECK(has(csv_error(head + body + ",20,1000,5\n"), "empty run label"));
}

TEST_CASE("time must increase within a run, without duplicates") {
    const std::string head = "run,t,thrust,speed\n";
    CHECK(has(csv_error(head + rows("a", 12) + "a,5,1000,5\n"), "f.csv:14:3: t = 5 is not increasing in run 'a'"));
    CHECK(has(csv_error(head + rows("a", 12) + "a,11,1000,5\n"), "f.csv:14:3: duplicate timestamp t = 11"));
    // Another run may reuse the same times.
    CHECK_NOTHROW(parse_trial_csv(head + rows("a", 12) + rows("b", 12), "f.csv"));
}

TEST_CASE("a run with fewer than 10 samples is refused") {
    const std::string head = "run,t,thrust,speed\n";
    const auto e = csv_error(head + rows("a", 12) + rows("b", 9));
    CHECK(has(e, "f.csv:22:1: run 'b' has 9 samples; at least 10"));
}

TEST_CASE("model file: fields, positivity, JSON") {
    auto err = [](const nlohmann::json& j) { return input_error_of([&] { (void)parse_model(j, "m.json"); }); };
    const nlohmann::json good = {{"mass", 1e7}, {"d", 1.5e4}, {"l", 2.0}, {"thrust_factor", 1.0}};
    const auto m = parse_model(good, "m.json");
    CHECK(m.mass == 1e7);
    CHECK(m.l == 2.0);
    auto bad = good;
    bad["mass"] = 0.0;
    CHECK(has(err(bad), "m.json: mass = 0 must be positive"));
    bad["mass"] = -3.0;
    CHECK(has(err(bad), "mass = -3 must be positive"));
    bad = good;
    bad.erase("l");
    CHECK(has(err(bad), "m.json: missing field 'l'"));
    bad = good;
    bad["d"] = "big";
    CHECK(has(err(bad), "field 'd' must be a number"));
    CHECK(has(err(nlohmann::json::array()), "must be a JSON object"));
    CHECK(has(input_error_of([] { (void)read_model("/nonexistent/model.json"); }), "cannot open"));
}

TEST_CASE("effect registry: ids, unknown ids, skip reasons") {
    const auto reg = catalogue();
    std::vector<std::string> ids;
    for (const auto& e : reg.fixed()) ids.push_back(e->id());
    CHECK(ids == std::vector<std::string>{"current", "sensor_bias", "added_mass", "resistance_scale", "exponent_shift",
                                          "linear_damping", "constant_resistance", "wind_drag", "engine_lag",
                                          "thrust_scale", "time_delay"});
    CHECK(reg.resolve("engine_lag")->param_names() == std::vector<std::string>{"tau"});
    CHECK(has(input_error_of([&] { (void)reg.resolve("warp_drive"); }), "unknown effect id 'warp_drive'"));
    const auto plain = parse_trial_csv("run,t,thrust,speed\n" + rows("a", 12), "f.csv");
    CHECK(reg.resolve("current")->skip_reason(plain).value() == "no 'heading' column");
    CHECK(reg.resolve("wind_drag")->skip_reason(plain).value() == "no 'wind' column");
    CHECK_FALSE(reg.resolve("added_mass")->skip_reason(plain).has_value());
    // A resolver extends the id grammar (how channel terms plug in).
    auto ext = catalogue();
    ext.add_resolver([](const std::string& id) -> effect_ptr {
        return id == "alias_bias" ? std::make_shared<effects::sensor_bias>() : nullptr;
    });
    CHECK(ext.resolve("alias_bias")->param_names() == std::vector<std::string>{"b"});
}

TEST_CASE("real CSV: quoted fields (RFC 4180), BOM, CRLF") {
    std::string body;
    for (int i = 0; i < 12; ++i)
        body += "\"run, \"\"one\"\"\"," + std::to_string(i) + ",\"1000\"," + std::to_string(5.0 + 0.01 * i) + "\r\n";
    const auto d = parse_trial_csv("\xEF\xBB\xBF\"run\",t,\"thrust\",speed\r\n" + body, "f.csv");
    REQUIRE(d.runs.size() == 1);
    CHECK(d.runs[0].label == "run, \"one\""); // embedded comma and doubled quotes
    CHECK(d.runs[0].thrust[3] == 1000.0);
    CHECK(d.runs[0].speed[11] == 5.11);
    // A quoted label may hold a line break; the next record's line numbers stay right.
    const auto multi = "run,t,thrust,speed\n\"a\nb\",0,1000,5\n" + rows("\"a\nb\"", 11, 1);
    CHECK(has(csv_error("run,t,thrust,speed\n\"a\nb\",0,1000,5\na,1,x,5\n"), "f.csv:4:5: column 'thrust': 'x'"));
    CHECK(parse_trial_csv(multi, "f.csv").runs.at(0).label == "a\nb");
    // Column numbers count characters of the line, quotes included.
    CHECK(has(csv_error("run,t,thrust,speed\n\"a\",\"0\",\"1000\",\"fast\"\n"), "f.csv:2:16: column 'speed': 'fast'"));
}

TEST_CASE("malformed quotes and ';'-separated files are refused with a hint") {
    CHECK(has(csv_error("run,t,thrust,speed\n\"a\"x,0,1000,5\n"), "f.csv:2:4: malformed quoted field"));
    CHECK(has(csv_error("run,t,thrust,speed\na,0,1000,5\n\"a,1,1000,5\n"), "f.csv:3:1: quoted field not closed"));
    CHECK(has(csv_error("run;t;thrust;speed\na;0;1000;5\n"),
              "f.csv:1:1: the header looks like ';'-separated: this reader takes ','-separated CSV"));
    CHECK(has(csv_error("\xEF\xBB\xBFrun;t;thrust;speed\r\n"), "looks like ';'-separated"));
}

TEST_CASE("times are run-local; the file's first time of each run is kept") {
    const auto d = parse_trial_csv("run,t,thrust,speed\n" + rows("a", 12, 1.7e9) + rows("b", 12, 5), "f.csv");
    CHECK(d.runs[0].t_offset == 1.7e9);
    CHECK(d.runs[0].t[0] == 0.0);
    CHECK(d.runs[0].t[11] == 11.0);
    CHECK(d.runs[1].t_offset == 5.0);
    CHECK(d.runs[1].t[1] == 1.0);
    // Messages still quote the file's times.
    CHECK(has(csv_error("run,t,thrust,speed\n" + rows("a", 12, 1.7e9) + "a,1700000005,1000,5\n"),
              "t = 1700000005 is not increasing"));
}
