// Runs the Unity package's PickcubeHandPicker under Mono against the stub UnityEngine types
// (UnityEngine.cs): a unit cube target, a hand moved near a corner, an edge and a face, and
// a moved target. Calls the Unity messages (OnEnable, Update, OnDrawGizmos, OnDisable) the
// way the engine would, by reflection. Also checks the Vector3[] / NativeArray<Vector3>
// uploads and the Matrix4x4 conversion.
using System;
using System.Reflection;
using Pickcube;
using Pickcube.Native;
using Unity.Collections;
using UnityEngine;

static class PickerRunner
{
    static int checks, failures;

    static void Check(bool cond, string what)
    {
        checks++;
        if (!cond) { failures++; Console.Error.WriteLine("CHECK failed: " + what); }
    }

    static void Message(object target, string name)
    {
        MethodInfo m = target.GetType().GetMethod(name, BindingFlags.Instance | BindingFlags.NonPublic | BindingFlags.Public);
        m.Invoke(target, null);
    }

    static Mesh UnitCube()
    {
        var mesh = new Mesh();
        mesh.vertices = new[] {
            new Vector3(0, 0, 0), new Vector3(1, 0, 0), new Vector3(1, 1, 0), new Vector3(0, 1, 0),
            new Vector3(0, 0, 1), new Vector3(1, 0, 1), new Vector3(1, 1, 1), new Vector3(0, 1, 1) };
        mesh.triangles = new[] { 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                 3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5 };
        return mesh;
    }

    static unsafe int Main()
    {
        // Where the binding would load the library from: "__Internal" only for static players.
        Check(Api.Lib == "pickcube", "desktop/editor library name: " + Api.Lib);

        var targetTransform = new Transform { name = "cube" };
        targetTransform.position = new Vector3(2, 0, 0);
        var filter = new MeshFilter { name = "cube", sharedMesh = UnitCube(), transform = targetTransform };
        var hand = new Transform { name = "hand" };
        var picker = new PickcubeHandPicker { hand = hand, targets = new[] { filter }, pickDistance = 0.1f, snapTolerance = 0.1f };

        Message(picker, "OnEnable");
        hand.position = new Vector3(2.97f, 0.96f, 1.02f);   // near corner (3, 1, 1)
        Message(picker, "Update");
        Check(picker.CurrentHit.Kind == EntityKind.Vertex, "corner: vertex hit, got " + picker.CurrentHit.Kind);
        Check(Math.Abs(picker.CurrentHit.Point.x - 3) < 1e-6 && Math.Abs(picker.CurrentHit.Point.y - 1) < 1e-6,
              "corner point (3, 1, 1): " + picker.CurrentHit.Point);
        Check(picker.CurrentHit.UserData == 0, "user data names target 0");
        Check(picker.CurrentSnap.Mode == Api.PICKCUBE_SNAP_ENDPOINT, "snap at the corner: endpoint, got " + picker.CurrentSnap.Mode);

        hand.position = new Vector3(2.5f, 1.05f, 1.04f);    // above the edge y = 1, z = 1
        Message(picker, "Update");
        Check(picker.CurrentHit.Kind == EntityKind.Edge, "edge hit, got " + picker.CurrentHit.Kind);

        hand.position = new Vector3(2.4f, 0.4f, 1.05f);     // above the top face
        Message(picker, "Update");
        Check(picker.CurrentHit.Kind == EntityKind.Face, "face hit, got " + picker.CurrentHit.Kind);
        Check(Math.Abs(picker.CurrentHit.Normal.z - 1) < 1e-9, "top face normal +z");

        hand.rotation = new Quaternion(0, 0, 0.3826834f, 0.9238795f);  // 45 degrees about z: cursor desc updated
        Message(picker, "Update");
        Check(picker.CurrentHit.Kind == EntityKind.Face, "rotated hand still on the face");

        targetTransform.position = new Vector3(10, 0, 0);   // move the target away
        targetTransform.hasChanged = true;
        Message(picker, "Update");
        Check(picker.CurrentHit.Kind == EntityKind.None, "moved target: nothing under the hand");

        Gizmos.Calls = 0;
        hand.position = new Vector3(10.5f, 0.5f, 1.05f);
        Message(picker, "Update");
        Message(picker, "OnDrawGizmos");
        Check(Gizmos.Calls >= 3, "gizmos drawn: " + Gizmos.Calls);
        Check(UnityEngine.Debug.Logged.Count >= 4, "changes logged: " + UnityEngine.Debug.Logged.Count);
        Message(picker, "OnDisable");

        // Direct uploads: Vector3[] and NativeArray<Vector3>, and Matrix4x4 -> column-major.
        using (var scene = new Scene())
        using (var cursor = new Pickcube.Cursor(0.05))
        {
            Mesh cube = UnitCube();
            MeshId a = scene.AddMesh(cube.vertices, cube.triangles);
            var nv = new NativeArray<Vector3>(cube.vertices);
            var nt = new NativeArray<int>(cube.triangles);
            MeshId b = scene.AddMesh(nv, nt);
            nv.Dispose(); nt.Dispose();
            Matrix4x4 m = Matrix4x4.TRS(new Vector3(0, 5, 0), Quaternion.identity, new Vector3(2, 2, 2));
            PickcubeTransform t = m.ToPickcube();
            Check(t.m[13] == 5 && t.m[0] == 2 && t.m[15] == 1, "Matrix4x4 translation lands in m[12..14]");
            scene.AddObject(a, Transform_Identity(), 1);
            scene.AddObject(b, t, 2);
            scene.Commit();
            Hit h = cursor.Pick(scene, new PickcubeVec3d(2.01, 6.99, 1.0));   // corner (2, 7, 2)? no: (2,7,0..2) edge
            Check(h.Kind == EntityKind.Edge && h.UserData == 2, "scaled copy: edge x=2,y=7 hit, got " + h);
            Hit r = cursor.PickRay(scene, new Ray(new Vector3(0.5f, 0.5f, 5), new Vector3(0, 0, -1)));
            Check(r.Kind == EntityKind.Face && r.UserData == 1 && Math.Abs(r.Point.z - 1) < 1e-9, "ray onto the top face");
        }

        Console.WriteLine("PickerRunner (Mono, stub UnityEngine): " + checks + " checks, " + failures + " failures");
        return failures == 0 ? 0 : 1;
    }

    static PickcubeTransform Transform_Identity() { return Pickcube.Transforms.Identity; }
}
