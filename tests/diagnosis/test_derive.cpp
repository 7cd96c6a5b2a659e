// --derive NAME=EXPR and --speed NAME (data/derive.hpp): derived columns reproduce a hand
// computation (the KVLCC2 body-frame rotation, knots -> m/s); every error names what is wrong.
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/data/derive.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace sectan::diagnosis;

namespace {

// Earth-fixed speed/v and heading (deg) as in the KVLCC2 file; one run of 12 samples.
trial_data kvlcc2_like() {
    std::string text = "run,t,thrust,speed,v,r,heading,speed_kn\n";
    for (int i = 0; i < 12; ++i) {
        const double h = -20.0 + 5.0 * i, u = 1.1 + 0.01 * i, v = 0.2 - 0.03 * i;
        text += "Z," + std::to_string(100.0 + 0.05 * i) + ",41.6," + std::to_string(u) + "," + std::to_string(v) +
                ",0.01," + std::to_string(h) + "," + std::to_string(10.0 + i) + "\n";
    }
    return parse_trial_csv(text, "z.csv");
}

std::string parse_error(const std::string& arg) {
    return input_error_of([&] { (void)parse_derive(arg); });
}

std::string derive_error(const std::string& arg) {
    return input_error_of([&] {
        auto d = kvlcc2_like();
        derive_columns(d, {parse_derive(arg)});
    });
}

} // namespace

TEST_CASE("the KVLCC2 body-frame rotation and knots -> m/s as one-liners match a hand computation") {
    auto data = kvlcc2_like();
    derive_columns(data, {parse_derive("u_b=speed*cos(heading deg)+v*sin(heading deg)"),
                          parse_derive("v_b = -speed*sin(heading deg) + v*cos(heading deg)"),
                          parse_derive("ms=speed_kn*1852/3600"), parse_derive("vr=v_b*r")});
    const auto& r = data.runs.at(0);
    REQUIRE(data.channel_names == std::vector<std::string>{"v", "r", "speed_kn", "u_b", "v_b", "ms", "vr"});
    for (std::size_t i = 0; i < r.size(); ++i) {
        const double h = r.heading[i] * std::numbers::pi / 180, u = r.speed[i], v = r.channels.at("v")[i];
        CHECK(r.channels.at("u_b")[i] == Approx(u * std::cos(h) + v * std::sin(h)).epsilon(1e-14));
        CHECK(r.channels.at("v_b")[i] == Approx(-u * std::sin(h) + v * std::cos(h)).epsilon(1e-14));
        CHECK(r.channels.at("ms")[i] == Approx(r.channels.at("speed_kn")[i] * 0.514444444444444).epsilon(1e-14));
        CHECK(r.channels.at("vr")[i] == Approx(r.channels.at("v_b")[i] * 0.01).epsilon(1e-14));
    }
    // Sample 5 by hand: heading 0 deg, so u_b = speed and v_b = v; sample 1: heading -20 deg,
    // speed 1.1, v 0.2: u_b = 1.1*0.9396926 - 0.2*0.3420201 = 0.9652578.
    CHECK(r.channels.at("u_b")[4] == Approx(1.14).epsilon(1e-12));
    CHECK(r.channels.at("v_b")[4] == Approx(0.08).epsilon(1e-12));
    CHECK(r.channels.at("u_b")[0] == Approx(0.9652578).epsilon(1e-7));
    CHECK(r.channels.at("ms")[2] == Approx(12 * 0.5144444).epsilon(1e-7));

    select_speed(data, "u_b");
    CHECK(r.speed[4] == Approx(1.14).epsilon(1e-12));
    CHECK(r.channels.count("u_b") == 0);
    CHECK(std::find(data.channel_names.begin(), data.channel_names.end(), "u_b") == data.channel_names.end());
    select_speed(data, "speed"); // the default changes nothing
    CHECK(r.speed[0] == Approx(0.9652578).epsilon(1e-7));
}

TEST_CASE("operators: precedence, unary minus, power, t, functions") {
    auto data = kvlcc2_like();
    derive_columns(data, {parse_derive("a=-2^2"), parse_derive("b=2^3^2"), parse_derive("c=(1+2)*3-4/2"),
                          parse_derive("d=t"), parse_derive("e=sqrt(abs(-16))+sin(0)+cos(0)"),
                          parse_derive("f=(90) deg")});
    const auto& c = data.runs[0].channels;
    CHECK(c.at("a")[0] == -4);
    CHECK(c.at("b")[0] == 512);
    CHECK(c.at("c")[0] == 7);
    CHECK(c.at("d")[3] == Approx(0.15).epsilon(1e-12)); // run-local time
    CHECK(c.at("e")[0] == 5);
    CHECK(c.at("f")[0] == Approx(std::numbers::pi / 2).epsilon(1e-15));
}

TEST_CASE("a derived heading or wind fills the optional column when the file has none") {
    std::string text = "run,t,thrust,speed,psi_rad\n";
    for (int i = 0; i < 10; ++i) text += "a," + std::to_string(i) + ",10,1," + std::to_string(0.1 * i) + "\n";
    auto data = parse_trial_csv(text, "p.csv");
    REQUIRE_FALSE(data.has_heading);
    derive_columns(data, {parse_derive("heading=psi_rad*180/_pi")});
    CHECK(data.has_heading);
    CHECK(data.runs[0].heading[5] == Approx(0.5 * 180 / std::numbers::pi).epsilon(1e-12));
}

TEST_CASE("bad --derive and --speed: one line naming the expression, the column, the name or the sample") {
    CHECK(derive_error("u_b=speed*cos(headin deg)") ==
          "z.csv: --derive 'u_b=speed*cos(headin deg)', column 15: unknown column 'headin' (columns: t, thrust, "
          "speed, heading, v, r, speed_kn)");
    CHECK(parse_error("u_b=speed*cos(heading deg") ==
          "--derive 'u_b=speed*cos(heading deg', column 26: missing ')'");
    CHECK(parse_error("x=speed*") ==
          "--derive 'x=speed*', column 9: unexpected end of the expression");
    CHECK(parse_error("x=3 4") ==
          "--derive 'x=3 4', column 5: unexpected value \"4\" found");
    CHECK(parse_error("x=speed $ 2") ==
          "--derive 'x=speed $ 2', column 9: unexpected '$'");
    CHECK(parse_error("x=cos(deg(heading))") ==
          "--derive 'x=cos(deg(heading))', column 7: 'deg' is a postfix operator, not a function: write 'x deg' or "
          "'(x) deg', not 'deg(x)'");
    CHECK(parse_error("speed*2") ==
          "--derive 'speed*2': expected NAME=EXPR (e.g. u_b=speed*cos(heading deg))");
    CHECK(parse_error("2x=speed") ==
          "--derive '2x=speed', column 1: the name '2x' must be a letter or '_' followed by letters, digits, '_'");
    CHECK(parse_error("x=") == "--derive 'x=', column 3: empty expression");
    CHECK(parse_error("x=x+1") == "--derive 'x=x+1': 'x' is defined in terms of itself");
    CHECK(derive_error("v=speed*2") ==
          "z.csv: --derive 'v=speed*2': 'v' is already a column; name the derived column differently (columns: t, "
          "thrust, speed, heading, v, r, speed_kn)");
    CHECK(derive_error("thrust=2*speed").find("'thrust' is already a column") != std::string::npos);
    CHECK(derive_error("s=sqrt(v)") ==
          "z.csv: --derive 's=sqrt(v)': run 'Z', sample 8 (t = 0.35 s run-local, 100.35 s in the file): the result "
          "-nan is not finite (v = -0.01)");
    CHECK(derive_error("q=1/(v-0.2)").find("run 'Z', sample 1 (t = 0 s run-local, 100 s in the file): the result inf "
                                           "is not finite (v = 0.2)") != std::string::npos);
    CHECK(input_error_of([] {
              auto d = kvlcc2_like();
              select_speed(d, "u_b");
          }) == "z.csv: --speed 'u_b' is not a channel of the data (channels: v, r, speed_kn; derive one with "
                "--derive NAME=EXPR)");
}
