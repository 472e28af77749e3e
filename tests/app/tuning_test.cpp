// app/tuning: the speed switches parsed one way from ZS_* variables and --tune, the flag winning,
// bad keys and values refused as input errors, and what they do to a render's options.
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "app/tuning.h"
#include "core/error.h"
#include "render/integrator.h"
#include "scene/scene.h"

namespace zs {
namespace {

/// An environment of the given variables only.
EnvironmentLookup environment(std::map<std::string, std::string> variables) {
  return [variables = std::move(variables)](const char* name) -> const char* {
    const auto it = variables.find(name);
    return it == variables.end() ? nullptr : it->second.c_str();
  };
}

/// The message of the input error `flag` raises ("" when it raises none).
std::string flag_error(const std::string& flag) {
  try {
    with_tune_flag({}, flag);
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2) << flag;
    EXPECT_EQ(e.loc().file, "--tune");
    return e.message();
  }
  return "";
}

TEST(Tuning, GoodValues) {
  const Tuning t = with_tune_flag(
      {}, "packets=4x2,packet_shadows=off,coherent=off,coherent_shadows=on,root_hints=0,"
          "bricks=8,embree_config=isa=avx2:threads=1,catalog_dir=/tmp/entries");
  ASSERT_TRUE(t.packets);
  EXPECT_EQ(t.packets->width, 4);
  EXPECT_EQ(t.packets->height, 2);
  EXPECT_EQ(t.packet_shadows, false);
  EXPECT_EQ(t.coherent, false);
  EXPECT_EQ(t.coherent_shadows, true);
  EXPECT_EQ(t.root_hints, false);
  EXPECT_EQ(t.bricks, 8);
  EXPECT_EQ(t.embree_config, "isa=avx2,threads=1");  // ':' stands for Embree's own ','
  EXPECT_EQ(t.catalog_dir, "/tmp/entries");
  EXPECT_EQ(with_tune_flag({}, "packets=off").packets->width, 0);
  EXPECT_EQ(with_tune_flag({}, "bricks=0").bricks, 0);
  EXPECT_EQ(with_tune_flag({}, "bricks=128").bricks, 128);
  EXPECT_FALSE(with_tune_flag({}, "bricks=auto").bricks.has_value());
  EXPECT_FALSE(with_tune_flag({}, "").coherent.has_value());
}

TEST(Tuning, UnknownKeyIsAnInputErrorWithASuggestion) {
  const std::string message = flag_error("coherant=off");
  EXPECT_NE(message.find("unknown tuning key 'coherant'"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'coherent'"), std::string::npos) << message;
  EXPECT_NE(message.find("packets, packet_shadows"), std::string::npos) << message;
}

TEST(Tuning, MalformedValuesNameTheKeyAndWhatItTakes) {
  EXPECT_NE(flag_error("bricks=7").find("bricks=7: expected auto, 0 (off) or a power of two"),
            std::string::npos);
  EXPECT_NE(flag_error("bricks=256").find("bricks=256"), std::string::npos);
  EXPECT_NE(flag_error("bricks=8x").find("bricks=8x"), std::string::npos);
  EXPECT_NE(flag_error("bricks=-4").find("bricks=-4"), std::string::npos);
  EXPECT_NE(flag_error("packets=3x2").find("packets=3x2: expected off or WxH"), std::string::npos);
  EXPECT_NE(flag_error("packets=8").find("packets=8"), std::string::npos);
  EXPECT_NE(flag_error("packets=4x2x1").find("packets=4x2x1"), std::string::npos);
  EXPECT_NE(flag_error("coherent=yes").find("coherent=yes: expected on or off"), std::string::npos);
  EXPECT_NE(flag_error("catalog_dir=").find("catalog_dir=: expected a directory"), std::string::npos);
  EXPECT_NE(flag_error("bricks").find("'bricks': expected key=value"), std::string::npos);
  EXPECT_NE(flag_error("traversal=direct").find("traversal=direct: expected auto"),
            std::string::npos);
}

TEST(Tuning, EnvironmentVariablesParseTheSameWay) {
  const Tuning t = tuning_from_environment(environment(
      {{"ZS_BRICKS", "16"}, {"ZS_COHERENT", "off"}, {"ZS_PACKETS", "0"}, {"ZS_ROOT_HINTS", ""}}));
  EXPECT_EQ(t.bricks, 16);
  EXPECT_EQ(t.coherent, false);  // "off" is off (it used to mean on: only "0" was)
  EXPECT_EQ(t.packets->width, 0);
  EXPECT_FALSE(t.root_hints.has_value());  // empty: unset
  try {
    tuning_from_environment(environment({{"ZS_BRICKS", "8 "}}));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_EQ(e.loc().file, "ZS_BRICKS");  // not atoi's 8
    EXPECT_NE(e.message().find("bricks=8 : expected"), std::string::npos) << e.message();
  }
}

TEST(Tuning, TheFlagWinsOverTheEnvironment) {
  const Tuning env = tuning_from_environment(
      environment({{"ZS_BRICKS", "16"}, {"ZS_COHERENT", "0"}, {"ZS_EMBREE_CONFIG", "isa=sse2"}}));
  const Tuning t = with_tune_flag(env, "bricks=8,coherent=on");
  EXPECT_EQ(t.bricks, 8);
  EXPECT_EQ(t.coherent, true);
  EXPECT_EQ(t.embree_config, "isa=sse2");  // what the flag does not say stays
}

TEST(Tuning, AppliedToTheOptions) {
  const Tuning t = with_tune_flag({}, "packets=2x2,packet_shadows=off,root_hints=off,bricks=4");
  RenderOptions options;
  apply_tuning(t, options);
  EXPECT_EQ(options.packets.width, 2);
  EXPECT_EQ(options.packets.height, 2);
  EXPECT_EQ(options.packet_shadows, PacketShading::off);
  EXPECT_FALSE(options.root_hints);
  EXPECT_TRUE(options.coherent);  // unset: the command's choice
  SceneOverrides overrides;
  apply_tuning(t, overrides);
  EXPECT_EQ(overrides.bricks, 4);
  EXPECT_NE(tuning_json(options, overrides).find("\"packets\": \"2x2\""), std::string::npos);
  EXPECT_NE(tuning_json(options, overrides).find("\"bricks\": 4"), std::string::npos);
  EXPECT_EQ(options.traversal, Traversal::automatic);
  EXPECT_NE(tuning_json(options, overrides).find("\"traversal\": \"auto\""), std::string::npos);
  apply_tuning(with_tune_flag({}, "traversal=embree"), options);
  EXPECT_EQ(options.traversal, Traversal::embree);
  EXPECT_NE(tuning_json(options, overrides).find("\"traversal\": \"embree\""), std::string::npos);
  apply_tuning(with_tune_flag({}, "traversal=auto"), options);
  EXPECT_EQ(options.traversal, Traversal::automatic);
}

TEST(Tuning, CoherentOnlySwitchesOff) {
  // compare's reference renders one Jet per ray whatever the switch says.
  RenderOptions reference{.coherent = false};
  apply_tuning(with_tune_flag({}, "coherent=on"), reference);
  EXPECT_FALSE(reference.coherent);
  RenderOptions options;
  apply_tuning(with_tune_flag({}, "coherent=off,coherent_shadows=off"), options);
  EXPECT_FALSE(options.coherent);
  EXPECT_FALSE(options.coherent_shadows);
  EXPECT_NE(tuning_json(options, {}).find("\"coherent\": \"off\""), std::string::npos);
  EXPECT_NE(tuning_json(options, {}).find("\"bricks\": \"auto\""), std::string::npos);
}

}  // namespace
}  // namespace zs
