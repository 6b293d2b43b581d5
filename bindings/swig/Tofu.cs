// Tofu.cs: the idiomatic C# layer over the SWIG binding (Tofu.Native).
// Owners are IDisposable (use `using`), arrays are double[] / uint[] / byte[]
// copies, errors are TofuException (thrown by the generated code for every
// tofu_status that is not TOFU_OK). No physics here: every call is a tofu_*
// function. Lifetimes are the C API's: a Mesh must outlive its Worlds; a
// World and a Device must outlive their Runner.
using System;
using Tofu.Native;

namespace Tofu
{
    /// <summary>A failed libtofu call: its status and the library's sentence.</summary>
    public class TofuException : Exception
    {
        public tofu_status Status { get; }
        public string StatusName => TofuNative.tofu_status_string(Status);
        public TofuException(tofu_status status, string message) : base(message) { Status = status; }
    }

    internal static class Check
    {
        internal static void Length(string what, int got, long want)
        {
            if (got != want)
                throw new TofuException(tofu_status.TOFU_E_INVALID_ARGUMENT,
                    what + " must hold " + want + " values, got " + got);
        }
        internal static void Alive(object handle, string what)
        {
            if (handle == null) throw new ObjectDisposedException(what);
        }
    }

    public static class Library
    {
        /// <summary>"0.2.0": the version of the loaded libtofu.</summary>
        public static string Version
        {
            get
            {
                uint v = TofuNative.tofu_version();
                return (v / 10000) + "." + (v / 100 % 100) + "." + (v % 100);
            }
        }
    }

    /// <summary>An immutable tetrahedral spring network.</summary>
    public sealed class Mesh : IDisposable
    {
        internal SWIGTYPE_p_tofu_mesh Handle;
        private Mesh(SWIGTYPE_p_tofu_mesh h) { Handle = h; }

        public static Mesh Build(tofu_mesh_def def)
        {
            SWIGTYPE_p_tofu_mesh h;
            TofuNative.tofu_mesh_build(def, out h);
            return new Mesh(h);
        }
        /// <summary>A box of full extents (m) with its bottom centre at the origin (default: the paper's cube).</summary>
        public static Mesh Box(double sizeX = 0.03, double sizeY = 0.03, double sizeZ = 0.03, double spacing = 0.0034)
        {
            tofu_mesh_def d = TofuNative.tofu_mesh_def_default();
            d.shape = (int)tofu_shape.TOFU_SHAPE_BOX;  // an int32_t field naming a tofu_shape, as in C
            d.set_size(new[] { sizeX, sizeY, sizeZ });
            d.spacing = spacing;
            return Build(d);
        }
        public static Mesh Sphere(double radius, double spacing = 0.0034)
        {
            tofu_mesh_def d = TofuNative.tofu_mesh_def_default();
            d.shape = (int)tofu_shape.TOFU_SHAPE_SPHERE;  // an int32_t field naming a tofu_shape, as in C
            d.radius = radius;
            d.spacing = spacing;
            return Build(d);
        }
        public static Mesh Cylinder(double radius, double height, double spacing = 0.0034)
        {
            tofu_mesh_def d = TofuNative.tofu_mesh_def_default();
            d.shape = (int)tofu_shape.TOFU_SHAPE_CYLINDER;  // an int32_t field naming a tofu_shape, as in C
            d.radius = radius;
            d.height = height;
            d.spacing = spacing;
            return Build(d);
        }
        public static Mesh FromFile(string path, double spacing = 0.0034)
        {
            tofu_mesh_def d = TofuNative.tofu_mesh_def_default();
            d.spacing = spacing;
            SWIGTYPE_p_tofu_mesh h;
            TofuNative.tofu_mesh_build_from_file(path, d, out h);
            return new Mesh(h);
        }
        /// <summary>nodes: 3 per node (m); tets: 4 node indices per tet.</summary>
        public static Mesh FromTets(double[] nodes, uint[] tets)
        {
            Check.Length("nodes", nodes.Length, nodes.Length / 3 * 3);
            Check.Length("tets", tets.Length, tets.Length / 4 * 4);
            SWIGTYPE_p_tofu_mesh h;
            TofuNative.tofu_mesh_from_tets(nodes, (uint)(nodes.Length / 3), tets, (uint)(tets.Length / 4), out h);
            return new Mesh(h);
        }
        /// <summary>nodes: 3 per node (m); springs: 2 node indices per spring.</summary>
        public static Mesh FromSprings(double[] nodes, uint[] springs)
        {
            Check.Length("nodes", nodes.Length, nodes.Length / 3 * 3);
            Check.Length("springs", springs.Length, springs.Length / 2 * 2);
            SWIGTYPE_p_tofu_mesh h;
            TofuNative.tofu_mesh_from_springs(nodes, (uint)(nodes.Length / 3), springs, (uint)(springs.Length / 2), out h);
            return new Mesh(h);
        }

        public tofu_mesh_info Info
        {
            get
            {
                Check.Alive(Handle, "Mesh");
                var i = new tofu_mesh_info();
                TofuNative.tofu_mesh_get_info(Handle, i);
                return i;
            }
        }
        public int NodeCount => (int)Info.node_count;
        public int SpringCount => (int)Info.spring_count;
        public int TetCount => (int)Info.tet_count;
        /// <summary>A copy: 3 per node.</summary>
        public double[] RestPositions
        {
            get { var a = new double[3 * NodeCount]; TofuNative.tofu_cs_mesh_rest_positions(Handle, a, (uint)a.Length); return a; }
        }
        public double[] RestLengths
        {
            get { var a = new double[SpringCount]; TofuNative.tofu_cs_mesh_rest_lengths(Handle, a, (uint)a.Length); return a; }
        }
        /// <summary>A copy: 2 node indices per spring.</summary>
        public uint[] Springs
        {
            get { var a = new uint[2 * SpringCount]; TofuNative.tofu_cs_mesh_springs(Handle, a, (uint)a.Length); return a; }
        }

        public void Dispose()
        {
            if (Handle != null) TofuNative.tofu_mesh_destroy(Handle);
            Handle = null;
        }
    }

    /// <summary>The tools: the paper's sticks and the primitive shapes.</summary>
    public static class Tools
    {
        public static tofu_tool_def RoundStick() => TofuNative.tofu_tool_round_stick();
        public static tofu_tool_def SquareStick() => TofuNative.tofu_tool_square_stick();
        public static tofu_tool_def DiagonalStick() => TofuNative.tofu_tool_diagonal_stick();
        public static tofu_tool_def Cylinder(double radius, double length)
        {
            var t = TofuNative.tofu_tool_round_stick();
            t.shape = (int)tofu_tool_shape.TOFU_TOOL_CYLINDER; t.radius = radius; t.length = length;
            return t;
        }
        public static tofu_tool_def Box(double width, double depth, double length)
        {
            var t = TofuNative.tofu_tool_square_stick();
            t.shape = (int)tofu_tool_shape.TOFU_TOOL_BOX; t.width = width; t.depth = depth; t.length = length;
            return t;
        }
        public static tofu_tool_def Sphere(double radius)
        {
            var t = TofuNative.tofu_tool_round_stick();
            t.shape = (int)tofu_tool_shape.TOFU_TOOL_SPHERE; t.radius = radius;
            return t;
        }
    }

    /// <summary>What the last tick produced, as plain C# values.</summary>
    public sealed class Report
    {
        public double Time;
        public ulong Tick;
        public double[] ToolForce = new double[3];          // N, eq 6
        public double[] ToolForceFiltered = new double[3];  // N, eq 7: what a device renders
        public uint ContactCount, GroundContactCount, SpringsCutLastTick, SpringsAlive;
        public double KineticEnergy, PotentialEnergy;

        internal Report(tofu_step_report r)
        {
            Time = r.time; Tick = r.tick;
            r.get_tool_force(ToolForce);
            r.get_tool_force_filtered(ToolForceFiltered);
            ContactCount = r.contact_count; GroundContactCount = r.ground_contact_count;
            SpringsCutLastTick = r.springs_cut_last_tick; SpringsAlive = r.springs_alive;
            KineticEnergy = r.kinetic_energy; PotentialEnergy = r.potential_energy;
        }
    }

    /// <summary>The mutable state of one simulation, stepped by fixed ticks.</summary>
    public sealed class World : IDisposable
    {
        internal SWIGTYPE_p_tofu_world Handle;
        private readonly Mesh mesh;  // kept alive for the GC; Dispose order is the host's
        private readonly int nodes, springs;

        public World(Mesh mesh) : this(mesh, TofuNative.tofu_world_def_default()) { }
        public World(Mesh mesh, tofu_world_def def)
        {
            Check.Alive(mesh.Handle, "Mesh");
            TofuNative.tofu_world_create(mesh.Handle, def, out Handle);
            this.mesh = mesh;
            nodes = mesh.NodeCount;
            springs = mesh.SpringCount;
        }
        /// <summary>The default model: the solid, calibrated to a soft tofu (docs/material.md).</summary>
        public static tofu_world_def DefaultDef() => TofuNative.tofu_world_def_default();
        /// <summary>The paper's model exactly: Table 1, eqs 1-8.</summary>
        public static tofu_world_def PaperDef() => TofuNative.tofu_world_def_paper();

        public Mesh Mesh => mesh;
        public int NodeCount => nodes;
        public int SpringCount => springs;

        public void SetTool(tofu_tool_def tool) { TofuNative.tofu_world_set_tool(H, tool); }
        public void ClearTool() { TofuNative.tofu_world_set_tool(H, null); }
        public void SetConvexHullTool(double[] points)
        {
            Check.Length("points", points.Length, points.Length / 3 * 3);
            TofuNative.tofu_cs_world_set_hull_tool(H, points, (uint)(points.Length / 3));
        }
        /// <summary>Target pose for the next tick: tip position (m), orientation w,x,y,z (null: identity).</summary>
        public void SetToolPose(double[] position, double[] orientation = null)
        {
            Check.Length("position", position.Length, 3);
            if (orientation != null) Check.Length("orientation", orientation.Length, 4);
            TofuNative.tofu_world_set_tool_pose(H, position, orientation);
        }
        public void Step(uint ticks = 1) { TofuNative.tofu_world_step(H, ticks); }
        /// <summary>Another thread may call this during Step: Step then throws (TOFU_E_CANCELLED) between two ticks.</summary>
        public void Cancel() { TofuNative.tofu_world_cancel(H); }
        public Report Report
        {
            get { var r = new tofu_step_report(); TofuNative.tofu_world_get_report(H, r); return new Report(r); }
        }
        /// <summary>Copies of the state: 3 per node, 1 per node, 1 per spring (0 = cut).</summary>
        public double[] Positions
        {
            get { var a = new double[3 * nodes]; TofuNative.tofu_cs_world_positions(H, a, (uint)a.Length); return a; }
        }
        public double[] Velocities
        {
            get { var a = new double[3 * nodes]; TofuNative.tofu_cs_world_velocities(H, a, (uint)a.Length); return a; }
        }
        public double[] Masses
        {
            get { var a = new double[nodes]; TofuNative.tofu_cs_world_masses(H, a, (uint)a.Length); return a; }
        }
        public byte[] SpringAlive
        {
            get { var a = new byte[springs]; TofuNative.tofu_cs_world_spring_alive(H, a, (uint)a.Length); return a; }
        }
        /// <summary>Overwrite positions and/or velocities (3 per node each; null keeps that part).</summary>
        public void SetState(double[] positions, double[] velocities = null)
        {
            if (positions != null) Check.Length("positions", positions.Length, 3 * nodes);
            if (velocities != null) Check.Length("velocities", velocities.Length, 3 * nodes);
            TofuNative.tofu_cs_world_set_state(H, positions, velocities);
        }

        internal SWIGTYPE_p_tofu_world H { get { Check.Alive(Handle, "World"); return Handle; } }
        public void Dispose()
        {
            if (Handle != null) TofuNative.tofu_world_destroy(Handle);
            Handle = null;
        }
    }

    /// <summary>A haptic device from a plugin (by name along TOFU_PLUGIN_PATH, or by path).</summary>
    public sealed class Device : IDisposable
    {
        internal SWIGTYPE_p_tofu_device Handle;
        public Device(string nameOrPath, string configJson = "{}")
        {
            TofuNative.tofu_device_open(nameOrPath, configJson, out Handle);
        }
        public void Start() { TofuNative.tofu_device_start(H); }
        public void Stop() { TofuNative.tofu_device_stop(H); }
        public double[] ReadPosition()
        {
            var s = new tofu_device_state();
            TofuNative.tofu_device_read_state(H, s);
            var p = new double[3];
            s.get_position(p);
            return p;
        }
        public void WriteForce(double[] force)
        {
            Check.Length("force", force.Length, 3);
            TofuNative.tofu_device_write_force(H, force);
        }
        public tofu_device_info Info
        {
            get { var i = new tofu_device_info(); TofuNative.tofu_device_get_info(H, i); return i; }
        }
        public tofu_device_stats Stats
        {
            get { var s = new tofu_device_stats(); TofuNative.tofu_device_get_stats(H, s); return s; }
        }
        internal SWIGTYPE_p_tofu_device H { get { Check.Alive(Handle, "Device"); return Handle; } }
        public void Dispose()
        {
            if (Handle != null) TofuNative.tofu_device_close(Handle);
            Handle = null;
        }
    }

    /// <summary>libtofu's real-time servo thread driving a World and a Device.</summary>
    public sealed class Runner : IDisposable
    {
        internal SWIGTYPE_p_tofu_runner Handle;
        public Runner(World world, Device device, tofu_runner_def def = null)
        {
            TofuNative.tofu_runner_create(world.H, device.H, def ?? TofuNative.tofu_runner_def_default(), out Handle);
        }
        public void Start() { TofuNative.tofu_runner_start(H); }
        public void Stop() { TofuNative.tofu_runner_stop(H); }
        public tofu_runner_stats Stats
        {
            get { var s = new tofu_runner_stats(); TofuNative.tofu_runner_get_stats(H, s); return s; }
        }
        /// <summary>The newest snapshot's scalars (tick, report, force sent).</summary>
        public tofu_snapshot Snapshot()
        {
            var s = TofuNative.tofu_snapshot_default();
            TofuNative.tofu_runner_snapshot(H, s);
            return s;
        }
        internal SWIGTYPE_p_tofu_runner H { get { Check.Alive(Handle, "Runner"); return Handle; } }
        public void Dispose()
        {
            if (Handle != null) TofuNative.tofu_runner_destroy(Handle);
            Handle = null;
        }
    }
}
