// Checks of the C# binding beyond the docs example: errors map to
// TofuException with the status and sentence, copies are copies, cutting
// happens at the threshold, devices and the runner work from C#.
using System;
using System.Threading;
using Tofu;
using Tofu.Native;

public static class TofuTests
{
    static int failures = 0, passed = 0;

    static void Expect(bool cond, string what)
    {
        if (cond) { ++passed; return; }
        ++failures;
        Console.WriteLine("FAIL: " + what);
    }

    static void ExpectThrows(tofu_status status, string fragment, Action a, string what)
    {
        try { a(); Expect(false, what + ": no exception"); }
        catch (TofuException e)
        {
            Expect(e.Status == status, what + ": status " + e.Status + ", wanted " + status);
            Expect(e.Message.Contains(fragment), what + ": message '" + e.Message + "' lacks '" + fragment + "'");
        }
    }

    static tofu_world_def Bare()
    {
        tofu_world_def d = World.PaperDef();  // the spring-pair checks are the paper's eqs
        d.set_gravity(new[] { 0.0, 0.0, 0.0 });
        d.features = d.features & ~(uint)TofuNative.TOFU_FEATURE_GROUND;
        return d;
    }

    public static int Main()
    {
        Expect(TofuNative.tofu_version() == (uint)TofuNative.TOFU_VERSION, "version");
        // The def's newest field: the tick guard, on by default, settable.
        Expect(World.PaperDef().guard == 1 && World.DefaultDef().guard == 1, "the guard is on by default");
        ExpectThrows(tofu_status.TOFU_E_INVALID_ARGUMENT, "guard must be", () => {
            tofu_world_def d = World.PaperDef();
            d.guard = 2;
            using (var m = Mesh.Box()) using (var w = new World(m, d)) { }
        }, "guard 2");

        // Errors.
        ExpectThrows(tofu_status.TOFU_E_INVALID_ARGUMENT, "spacing", () => Mesh.Box(0.03, 0.03, 0.03, -1), "bad spacing");
        ExpectThrows(tofu_status.TOFU_E_IO, "nope.obj", () => Mesh.FromFile("/nonexistent/nope.obj"), "missing file");
        ExpectThrows(tofu_status.TOFU_E_PLUGIN, "no_such_device", () => new Device("no_such_device"), "missing plugin");
        ExpectThrows(tofu_status.TOFU_E_INVALID_ARGUMENT, "must hold", () => { using (var m = Mesh.Box()) using (var w = new World(m)) w.SetState(new double[3]); }, "short state");

        // Cutting exactly past 1.3 l0, and copies are copies.
        using (Mesh pair = Mesh.FromSprings(new[] { 0.0, 0, 0, 0.01, 0, 0 }, new uint[] { 0, 1 }))
        {
            tofu_world_def d = Bare();
            d.material.spring_k = 1e-12;
            d.material.damping_alpha = 0;
            using (World w = new World(pair, d))
            {
                w.SetState(null, new[] { -0.01, 0, 0, 0.01, 0, 0 });
                double[] before = w.Positions;
                w.Step(149);
                Expect(w.SpringAlive[0] == 1, "alive at 149 ticks");
                w.Step(3);
                Expect(w.SpringAlive[0] == 0, "cut at 152 ticks");
                Expect(before[3] == 0.01, "an old copy does not change");
                Expect(Math.Abs(w.Positions[3] - (0.01 + 0.01 * 0.152)) < 1e-12, "position after 152 ticks");
                Expect(w.Report.Tick == 152, "tick count");
            }
            Expect(pair.Springs[1] == 1 && Math.Abs(pair.RestLengths[0] - 0.01) < 1e-15, "mesh arrays");
        }

        // Device and runner (with the simulated plugin on TOFU_PLUGIN_PATH).
        string press = "{\"mode\": \"script\", \"press\": {\"start\": [0, 0.031, 0], \"speed\": 0.001, \"depth\": 0.031}}";
        ExpectThrows(tofu_status.TOFU_E_PARSE, "bogus", () => new Device("simulated", "{\"bogus\": 1}"), "bad config");
        using (Mesh mesh = Mesh.Box(0.02, 0.02, 0.02, 0.0034))
        using (World world = new World(mesh))
        using (Device dev = new Device("simulated", press))
        {
            world.SetTool(Tools.RoundStick());
            Expect(Math.Abs(dev.Info.max_force - 3.3) < 1e-12, "device max force");
            tofu_runner_def def = TofuNative.tofu_runner_def_default();
            def.realtime_priority = 0;
            using (Runner runner = new Runner(world, dev, def))
            {
                runner.Start();
                // Until the servo thread has run 100 ticks (a minute: a hang), not
                // a fixed sleep: on a loaded machine 300 ms can hold fewer.
                for (int i = 0; i < 60000 && runner.Stats.ticks <= 100; ++i) Thread.Sleep(1);
                tofu_snapshot snap = runner.Snapshot();
                runner.Stop();
                Expect(snap.tick > 0, "snapshot tick");
                Expect(runner.Stats.ticks > 100, "runner ticks: " + runner.Stats.ticks);
            }
            Expect(dev.Stats.writes > 100, "forces written");
        }

        Console.WriteLine("{0} passed, {1} failed", passed, failures);
        return failures == 0 ? 0 : 1;
    }
}
