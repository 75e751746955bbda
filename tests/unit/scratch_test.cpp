// The per-task scratch (core/base/scratch.h): a lease hands out an object of the scratch's own,
// nested leases hold distinct objects (a recursion's buffers do not alias), and an object given
// back comes back to the next lease with what it held, capacity included.
#include "core/base/scratch.h"

#include <gtest/gtest.h>

#include <vector>

using namespace pivol;

TEST(Scratch, NestedLeasesHoldDistinctObjects) {
    Scratch scratch;
    const auto outer = scratch.take<std::vector<int>>();
    outer->assign(3, 1);
    {
        const auto inner = scratch.take<std::vector<int>>();
        EXPECT_NE(&*outer, &*inner);
        inner->assign(5, 2);
    }
    EXPECT_EQ(*outer, std::vector<int>(3, 1));
}

TEST(Scratch, AnObjectGivenBackIsLeasedAgainWithItsCapacity) {
    Scratch scratch;
    const std::vector<double>* first = nullptr;
    {
        const auto lease = scratch.take<std::vector<double>>();
        lease->resize(1000);
        lease->clear();
        first = &*lease;
    }
    const auto again = scratch.take<std::vector<double>>();
    EXPECT_EQ(&*again, first);
    EXPECT_GE(again->capacity(), 1000u);
}

TEST(Scratch, TypesHaveTheirOwnPools) {
    Scratch scratch;
    const auto numbers = scratch.take<std::vector<int>>();
    const auto words = scratch.take<std::vector<char>>();
    numbers->push_back(7);
    words->push_back('a');
    EXPECT_EQ(numbers->size(), 1u);
    EXPECT_EQ(words->size(), 1u);
}

TEST(Scratch, EachScratchHasItsOwnObjects) {
    Scratch a, b;
    const auto from_a = a.take<std::vector<int>>();
    const auto from_b = b.take<std::vector<int>>();
    EXPECT_NE(&*from_a, &*from_b);
}

TEST(ScratchDeathTest, ALeaseEndingOutOfOrderStopsTheProgram) {
    Scratch scratch;
    auto* first = new Scratch::Lease<std::vector<int>>(scratch.take<std::vector<int>>());
    {
        const auto second = scratch.take<std::vector<int>>();
        EXPECT_DEATH(delete first, "out of order");
    }
    delete first;
}
