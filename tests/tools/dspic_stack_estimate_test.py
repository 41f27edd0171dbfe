#!/usr/bin/env python3
"""tools/bench/dspic_stack_estimate.py (ctest Budget.StackEstimate).

The deepest-path walk on call graphs whose answer is counted here by hand,
and on the firmware: its deepest path starts at main, every handler has a
depth, and nesting costs the handlers' sum where one at a time costs the
deepest of them. Stdlib only (clang and llvm-objdump for the firmware).
"""
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools", "bench"))
import dspic_stack_estimate as se  # noqa: E402

CALL, HELPER = se.CALL_BYTES, se.HELPER_BYTES


class Walk(unittest.TestCase):
    def test_the_deepest_chain_of_frames_and_calls(self):
        frames = {"main": 2, "a": 10, "b": 20, "c": 50}
        refs = {"main": {"a", "c"}, "a": {"b"}, "b": set(), "c": {"__mspabi_divlli"}}
        depth, path, helpers = se.deepest("main", frames, refs)
        # main 2 + call + c 50 + call + helper, against main 2 + call + a 10 + call + b 20
        self.assertEqual(depth, 2 + CALL + 50 + CALL + HELPER)
        self.assertGreater(depth, 2 + CALL + 10 + CALL + 20)
        self.assertEqual([n for n, _ in path], ["main", "c", "__mspabi_divlli"])
        self.assertEqual(helpers, {"__mspabi_divlli"})

    def test_a_shared_callee_counts_on_each_path(self):
        frames = {"main": 0, "x": 8, "y": 30, "leaf": 6}
        refs = {"main": {"x", "y"}, "x": {"leaf"}, "y": {"leaf"}, "leaf": set()}
        self.assertEqual(se.deepest("main", frames, refs)[0], 0 + CALL + 30 + CALL + 6)

    def test_recursion_stops_the_estimate(self):
        frames = {"main": 0, "f": 4, "g": 4}
        refs = {"main": {"f"}, "f": {"g"}, "g": {"f"}}
        with self.assertRaises(SystemExit):
            se.deepest("main", frames, refs)


class Firmware(unittest.TestCase):
    def test_the_images_deepest_path_and_its_handlers(self):
        main_bytes, path, levels, _ = se.estimate()
        self.assertEqual(path[0][0], se.MAIN)
        self.assertEqual(main_bytes, sum(f for _, f in path) + CALL * (len(path) - 1))
        self.assertEqual([n for n, _, _ in levels], ["ADC", "UART1", "Timer1"])
        for _, b, _ in levels:
            self.assertGreaterEqual(b, se.INTERRUPT_BYTES + se.HANDLER_SAVES + CALL)  # each calls its driver
        self.assertTrue(se.nesting_disabled())  # board.h sets INTCON1.NSTDIS


if __name__ == "__main__":
    unittest.main()
