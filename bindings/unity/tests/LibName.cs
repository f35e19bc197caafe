// Prints the library name the binding's [DllImport]s use, and checks that every import uses
// it. Compiled once as is and once with -define:UNITY_IOS (a statically linked iOS player),
// where it must be "__Internal". Calls no native function.
using System;
using System.Reflection;
using System.Runtime.InteropServices;

static class LibName
{
    static int Main(string[] args)
    {
        string expected = args[0];
        int bad = 0, n = 0;
        foreach (MethodInfo m in typeof(Pickcube.Native.Api).GetMethods(BindingFlags.Public | BindingFlags.Static))
        {
            var a = (DllImportAttribute)Attribute.GetCustomAttribute(m, typeof(DllImportAttribute));
            if (a == null) continue;
            n++;
            if (a.Value != expected) { bad++; Console.Error.WriteLine(m.Name + " imports " + a.Value); }
        }
        Console.WriteLine("Api.Lib = " + Pickcube.Native.Api.Lib + "; " + n + " imports, " + bad + " from another library");
        return bad == 0 && n > 0 && Pickcube.Native.Api.Lib == expected ? 0 : 1;
    }
}
