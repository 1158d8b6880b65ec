// Fixture for GPU tests: one Vulkan context per test process with the validation layer on; a test fails
// on any validation error it caused, and fails (never skips) when no Vulkan device can be created.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "celkit/gpu/context.hpp"

namespace celkit::test {

class GpuTest : public ::testing::Test {
protected:
    static gpu::Context& context()
    {
        static std::unique_ptr<gpu::Context> ctx = [] {
            gpu::ContextOptions options;
            options.validation = true;
            return std::make_unique<gpu::Context>(options);
        }();
        return *ctx;
    }

    void SetUp() override { errors_before_ = context().validation_errors(); }
    void TearDown() override
    {
        EXPECT_EQ(context().validation_errors(), errors_before_)
            << "Vulkan validation error: " << context().last_validation_message();
    }

private:
    std::uint32_t errors_before_ = 0;
};

}  // namespace celkit::test
