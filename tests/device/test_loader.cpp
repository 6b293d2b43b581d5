// Finding and loading plugins: every failure is a clear status and sentence.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/stat.h>

#include <climits>
#include <string>
#include <vector>

#include "device_test_helpers.h"

using device_test::contains;

namespace {

class Loader : public ::testing::Test {
 protected:
  void SetUp() override { device_test::ensure_plugin_path(); }
  void TearDown() override { tofu_device_close(dev_); }
  tofu_device* dev_ = nullptr;
};

TEST_F(Loader, OpensAPluginByName) {
  ASSERT_EQ(tofu_device_open("echo", nullptr, &dev_), TOFU_OK) << tofu_last_error();
  EXPECT_STREQ(tofu_device_name(dev_), "echo");
  tofu_device_info info{};
  info.struct_size = sizeof info;
  ASSERT_EQ(tofu_device_get_info(dev_, &info), TOFU_OK);
  EXPECT_DOUBLE_EQ(info.max_force, 3.3);
}

TEST_F(Loader, OpensAPluginByPath) {
  ASSERT_EQ(tofu_device_open(device_test::echo_plugin_file().c_str(), "{}", &dev_), TOFU_OK)
      << tofu_last_error();
}

TEST_F(Loader, MissingNameIsAPluginErrorNamingTheFile) {
  EXPECT_EQ(tofu_device_open("no_such_device", nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "libtofu_device_no_such_device.so")) << tofu_last_error();
  EXPECT_EQ(dev_, nullptr);
}

TEST_F(Loader, MissingPathIsAPluginError) {
  EXPECT_EQ(tofu_device_open("/nonexistent/libtofu_device_x.so", nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "/nonexistent/libtofu_device_x.so")) << tofu_last_error();
}

TEST_F(Loader, NotALibraryGivesDlerrorsText) {
  std::string dir = device_test::scratch_dir("notalib");
  std::string file = dir + "/libtofu_device_junk.so";
  FILE* f = fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  fputs("this is not an ELF file\n", f);
  fclose(f);
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "cannot load device plugin")) << tofu_last_error();
  EXPECT_TRUE(contains(tofu_last_error(), "libtofu_device_junk.so")) << tofu_last_error();
}

TEST_F(Loader, MissingEntrySymbol) {
  EXPECT_EQ(tofu_device_open("nosymbol", nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "tofu_device_plugin_entry")) << tofu_last_error();
}

TEST_F(Loader, WrongAbiMajor) {
  EXPECT_EQ(tofu_device_open("badabi", nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "ABI 2.0")) << tofu_last_error();
}

TEST_F(Loader, TableTooSmall) {
  EXPECT_EQ(tofu_device_open("small", nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "smaller")) << tofu_last_error();
}

TEST_F(Loader, NewerLargerTableIsAccepted) {
  ASSERT_EQ(tofu_device_open("large", nullptr, &dev_), TOFU_OK) << tofu_last_error();
  ASSERT_EQ(tofu_device_start(dev_), TOFU_OK);
  ASSERT_EQ(tofu_device_set_force_rate_limit(dev_, 0), TOFU_OK);  // the write goes through whole
  const double f[3] = {0.5, 0, 0};
  EXPECT_EQ(tofu_device_write_force(dev_, f), TOFU_OK);
  tofu_device_state s{};
  s.struct_size = sizeof s;
  ASSERT_EQ(tofu_device_read_state(dev_, &s), TOFU_OK) << tofu_last_error();
  EXPECT_DOUBLE_EQ(s.position[0], 0.5);
}

TEST_F(Loader, MalformedJsonIsAParseError) {
  EXPECT_EQ(tofu_device_open("echo", "{\"max_force\": ", &dev_), TOFU_E_PARSE);
  EXPECT_TRUE(contains(tofu_last_error(), "not valid JSON")) << tofu_last_error();
  EXPECT_EQ(tofu_device_open("echo", "[1, 2]", &dev_), TOFU_E_PARSE);
  EXPECT_TRUE(contains(tofu_last_error(), "object")) << tofu_last_error();
}

TEST_F(Loader, UnknownKeyIsAParseErrorNamingIt) {
  EXPECT_EQ(tofu_device_open("echo", "{\"max_forse\": 2}", &dev_), TOFU_E_PARSE);
  EXPECT_TRUE(contains(tofu_last_error(), "max_forse")) << tofu_last_error();
  EXPECT_EQ(tofu_device_open("simulated", "{\"mode\": \"script\", \"pres\": {}}", &dev_),
            TOFU_E_PARSE);
  EXPECT_TRUE(contains(tofu_last_error(), "config.pres:")) << tofu_last_error();
}

TEST_F(Loader, FileWritableByOthersIsRefused) {
  std::string dir = device_test::scratch_dir("writable");
  std::string file = dir + "/libtofu_device_echo.so";
  ASSERT_TRUE(device_test::copy_file(device_test::echo_plugin_file(), file, 0777));
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "writable by group or others")) << tofu_last_error();
  ASSERT_EQ(chmod(file.c_str(), 0775), 0);  // group-writable: refused too
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_E_PLUGIN);
  ASSERT_EQ(chmod(file.c_str(), 0755), 0);
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_OK) << tofu_last_error();
}

// Every directory on the plugin's path is checked as the file is: a
// group- or world-writable one lets someone else replace the plugin. A
// sticky one (as /tmp, 1777) does not: there only an entry's owner may
// rename or remove it. A symbolic link is followed and its target checked.
TEST_F(Loader, DirectoryWritableByOthersOnThePathIsRefused) {
  const std::string dir = device_test::scratch_dir("writable_dir");
  const std::string open_dir = dir + "/open";
  ASSERT_EQ(mkdir(open_dir.c_str(), 0755), 0);
  const std::string file = open_dir + "/libtofu_device_echo.so";
  ASSERT_TRUE(device_test::copy_file(device_test::echo_plugin_file(), file, 0755));
  ASSERT_EQ(chmod(open_dir.c_str(), 01777), 0);
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_OK) << "sticky: " << tofu_last_error();
  tofu_device_close(dev_);
  dev_ = nullptr;
  for (mode_t mode : {0775, 0777, 0757}) {
    ASSERT_EQ(chmod(open_dir.c_str(), mode), 0);
    EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_E_PLUGIN) << std::oct << mode;
    EXPECT_TRUE(contains(tofu_last_error(), ("directory " + open_dir + " on its path").c_str())) << tofu_last_error();
    EXPECT_EQ(dev_, nullptr);
  }
  // Reached through a link from a trusted folder: the target's folder counts.
  const std::string link = dir + "/libtofu_device_linked.so";
  ASSERT_EQ(symlink(file.c_str(), link.c_str()), 0);
  EXPECT_EQ(tofu_device_open(link.c_str(), nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "writable by group or others")) << tofu_last_error();
  // By name along TOFU_PLUGIN_PATH too.
  {
    device_test::ScopedEnv env("TOFU_PLUGIN_PATH", open_dir.c_str());
    EXPECT_EQ(tofu_device_open("echo", nullptr, &dev_), TOFU_E_PLUGIN);
  }
  ASSERT_EQ(chmod(open_dir.c_str(), 0755), 0);
  EXPECT_EQ(tofu_device_open(link.c_str(), nullptr, &dev_), TOFU_OK) << tofu_last_error();
}

// A plugin file, or a directory on its path, owned by another user (here
// nobody, 65534) is refused even when only its owner may write it: that
// owner is not the user. Needs root to give a file away.
TEST_F(Loader, PluginOwnedBySomeoneElseIsRefused) {
  if (geteuid() != 0) GTEST_SKIP() << "only root can chown a file to another user";
  const std::string dir = device_test::scratch_dir("other_owner");
  const std::string sub = dir + "/theirs";
  ASSERT_EQ(mkdir(sub.c_str(), 0755), 0);
  const std::string file = sub + "/libtofu_device_echo.so";
  ASSERT_TRUE(device_test::copy_file(device_test::echo_plugin_file(), file, 0644));
  ASSERT_EQ(chown(file.c_str(), 65534, 65534), 0);
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), "belongs to uid 65534")) << tofu_last_error();
  EXPECT_TRUE(contains(tofu_last_error(), ("file " + file).c_str())) << tofu_last_error();
  ASSERT_EQ(chown(file.c_str(), 0, 0), 0);
  ASSERT_EQ(chown(sub.c_str(), 65534, 65534), 0);
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_E_PLUGIN);
  EXPECT_TRUE(contains(tofu_last_error(), ("directory " + sub).c_str())) << tofu_last_error();
  ASSERT_EQ(chown(sub.c_str(), 0, 0), 0);
  EXPECT_EQ(tofu_device_open(file.c_str(), nullptr, &dev_), TOFU_OK) << tofu_last_error();
}

// TOFU_PLUGIN_PATH entries are resolved: one that is the working directory
// under another name (/proc/self/cwd, a link to it, "<cwd>/.") is dropped.
TEST_F(Loader, PluginPathEntryResolvingToTheWorkingDirectoryIsIgnored) {
  const std::string dir = device_test::scratch_dir("cwd_alias");
  ASSERT_TRUE(device_test::copy_file(device_test::echo_plugin_file(), dir + "/libtofu_device_planted.so", 0755));
  const std::string alias = device_test::scratch_dir("cwd_alias_link") + "/here";
  ASSERT_EQ(symlink(dir.c_str(), alias.c_str()), 0);
  char old_cwd[PATH_MAX];
  ASSERT_NE(getcwd(old_cwd, sizeof old_cwd), nullptr);
  ASSERT_EQ(chdir(dir.c_str()), 0);
  std::vector<tofu_status> got;
  for (const std::string& entry : {std::string("/proc/self/cwd"), alias, dir + "/.", dir + "/../cwd_alias"}) {
    device_test::ScopedEnv env("TOFU_PLUGIN_PATH", entry.c_str());
    got.push_back(tofu_device_open("planted", nullptr, &dev_));
    tofu_device_close(dev_);
    dev_ = nullptr;
  }
  ASSERT_EQ(chdir(old_cwd), 0);
  for (tofu_status s : got) EXPECT_EQ(s, TOFU_E_PLUGIN);
  // The same folder is searched when it is not the working directory.
  device_test::ScopedEnv env("TOFU_PLUGIN_PATH", alias.c_str());
  EXPECT_EQ(tofu_device_open("planted", nullptr, &dev_), TOFU_OK) << tofu_last_error();
}

TEST_F(Loader, CurrentDirectoryIsNeverSearched) {
  std::string dir = device_test::scratch_dir("cwd");
  ASSERT_TRUE(device_test::copy_file(device_test::echo_plugin_file(),
                                     dir + "/libtofu_device_planted.so", 0755));
  char old_cwd[PATH_MAX];
  ASSERT_NE(getcwd(old_cwd, sizeof old_cwd), nullptr);
  ASSERT_EQ(chdir(dir.c_str()), 0);
  // Empty, "." and relative entries all mean the current directory.
  const std::string path = std::string("::.:plugins:") + TOFU_TEST_PLUGIN_PATH + ":";
  tofu_status s;
  {
    device_test::ScopedEnv env("TOFU_PLUGIN_PATH", path.c_str());
    s = tofu_device_open("planted", nullptr, &dev_);
  }
  ASSERT_EQ(chdir(old_cwd), 0);
  EXPECT_EQ(s, TOFU_E_PLUGIN);
  EXPECT_EQ(dev_, nullptr);
}

TEST_F(Loader, PluginPathIsSearchedInOrder) {
  std::string dir = device_test::scratch_dir("order");
  ASSERT_TRUE(device_test::copy_file(device_test::echo_plugin_file(),
                                     dir + "/libtofu_device_only_here.so", 0755));
  const std::string path = dir + ":" + TOFU_TEST_PLUGIN_PATH;
  device_test::ScopedEnv env("TOFU_PLUGIN_PATH", path.c_str());
  EXPECT_EQ(tofu_device_open("only_here", nullptr, &dev_), TOFU_OK) << tofu_last_error();
}

TEST_F(Loader, ListFindsLoadablePluginsWithDescriptions) {
  size_t count = 0;
  ASSERT_EQ(tofu_device_list(nullptr, 0, &count), TOFU_OK);
  ASSERT_GE(count, 4u);
  std::vector<tofu_device_plugin_desc> list(count);
  for (auto& d : list) d.struct_size = sizeof d;
  size_t again = 0;
  ASSERT_EQ(tofu_device_list(list.data(), list.size(), &again), TOFU_OK);
  ASSERT_EQ(again, count);
  auto find = [&](const char* name) -> const tofu_device_plugin_desc* {
    for (const auto& d : list)
      if (std::string(d.name) == name) return &d;
    return nullptr;
  };
  ASSERT_NE(find("simulated"), nullptr);
  EXPECT_GT(std::string(find("simulated")->description).size(), 10u);
  EXPECT_NE(find("phantom"), nullptr);
  EXPECT_NE(find("echo"), nullptr);
  EXPECT_NE(find("large"), nullptr);
  EXPECT_EQ(find("nosymbol"), nullptr);
  EXPECT_EQ(find("badabi"), nullptr);
  EXPECT_EQ(find("small"), nullptr);
}

TEST_F(Loader, NullArgumentsAreRefusedAndDestroyIsNullSafe) {
  EXPECT_EQ(tofu_device_open(nullptr, nullptr, &dev_), TOFU_E_INVALID_ARGUMENT);
  EXPECT_EQ(tofu_device_open("echo", nullptr, nullptr), TOFU_E_INVALID_ARGUMENT);
  tofu_device_close(nullptr);
  tofu_runner_destroy(nullptr);
  EXPECT_EQ(tofu_device_start(nullptr), TOFU_E_INVALID_ARGUMENT);
}

}  // namespace
