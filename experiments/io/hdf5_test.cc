// The one HDF5 layer (experiments/io/hdf5.h): strings round-trip, fixed-length strings from other
// tools read back, errors name the object and HDF5's own error printing is restored.
#include "experiments/io/hdf5.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace vfe::h5 {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "hdf5_test_" + std::to_string(::getpid()) + "_" + name;
}

TEST(Hdf5, StringsAndNumbersRoundTrip) {
  const std::string path = TempPath("roundtrip.h5");
  {
    QuietErrors quiet;
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(file.ok());
    WriteStringAttribute(file, "text", "grüße, 1/2");
    WriteStringAttribute(file, "text", "replaced");  // a second write replaces the first
    WriteStringListAttribute(file, "list", {"a", "", "c"});
    const std::vector<double> values = {1.5, -2.0, 3.25, 4.0, 5.0, 6.0};
    WriteDataset(file, "numbers", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {2, 3}, values.data(), "m/s");
    WriteStrings(file, "labels", {"x=1", "x=2"});
  }
  QuietErrors quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(ReadStringAttribute(file, "text"), "replaced");
  EXPECT_EQ(ReadStringAttribute(file, "absent"), "");
  EXPECT_FALSE(HasAttribute(file, "absent"));
  std::vector<hsize_t> dims;
  const std::vector<double> back = ReadNumbers<double>(file, "numbers", H5T_NATIVE_DOUBLE, &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(back, (std::vector<double>{1.5, -2.0, 3.25, 4.0, 5.0, 6.0}));
  Handle numbers(H5Dopen2(file, "numbers", H5P_DEFAULT), H5Dclose);
  EXPECT_EQ(ReadStringAttribute(numbers, "units"), "m/s");
  EXPECT_EQ(ReadStrings(file, "labels"), (std::vector<std::string>{"x=1", "x=2"}));
  EXPECT_TRUE(ReadStrings(file, "no_such_dataset").empty());
  std::remove(path.c_str());
}

TEST(Hdf5, ReadsFixedLengthStringAttributesOfOtherWriters) {
  const std::string path = TempPath("fixed.h5");
  QuietErrors quiet;
  {
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, 11);
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(file, "format", type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    ASSERT_GE(H5Awrite(attr, type, "vfe-imu-log"), 0);
    const double number = 2.0;
    WriteAttribute(file, "number", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &number);
  }
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  EXPECT_EQ(ReadStringAttribute(file, "format"), "vfe-imu-log");
  EXPECT_EQ(ReadScalarAttribute<double>(file, "number", H5T_NATIVE_DOUBLE, 0.0), 2.0);
  EXPECT_EQ(ReadScalarAttribute<double>(file, "absent", H5T_NATIVE_DOUBLE, -1.0), -1.0);
  try {
    ReadStringAttribute(file, "number");
    ADD_FAILURE() << "no error for a numeric attribute read as a string";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("attribute number is not a string"), std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
}

TEST(Hdf5, ErrorsNameTheObjectAndQuietErrorsRestoresTheHandler) {
  H5E_auto2_t before = nullptr;
  void* before_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &before, &before_data);
  {
    QuietErrors quiet;
    H5E_auto2_t inside = nullptr;
    void* inside_data = nullptr;
    H5Eget_auto2(H5E_DEFAULT, &inside, &inside_data);
    EXPECT_EQ(inside, nullptr);
    try {
      ReadNumbers<double>(hid_t(-1), "trials/nees", H5T_NATIVE_DOUBLE, nullptr);
      ADD_FAILURE() << "no error for a dataset that cannot be opened";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "HDF5: open trials/nees");
    }
  }
  H5E_auto2_t after = nullptr;
  void* after_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &after, &after_data);
  EXPECT_EQ(after, before);
  EXPECT_EQ(after_data, before_data);
}

}  // namespace
}  // namespace vfe::h5
