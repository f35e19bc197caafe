// Stand-ins for the few UnrealBuildTool types the plugin's Build.cs files use, so that they
// compile as C# with Mono's mcs (bindings/unreal/Pickcube/**/*.Build.cs). Not Unreal: this
// checks the C# is well formed against these signatures, nothing about UBT's behaviour.
using System.Collections.Generic;

namespace UnrealBuildTool
{
    public enum ModuleType { CPlusPlus, External }
    public enum CppStandardVersion { Default, Cpp17, Cpp20 }

    public sealed class UnrealTargetPlatform
    {
        readonly string name;
        UnrealTargetPlatform(string n) { name = n; }
        public override string ToString() { return name; }
        public static readonly UnrealTargetPlatform Win64 = new UnrealTargetPlatform("Win64");
        public static readonly UnrealTargetPlatform Mac = new UnrealTargetPlatform("Mac");
        public static readonly UnrealTargetPlatform Linux = new UnrealTargetPlatform("Linux");
        public static readonly UnrealTargetPlatform Android = new UnrealTargetPlatform("Android");
        public static readonly UnrealTargetPlatform IOS = new UnrealTargetPlatform("IOS");
    }

    public class ReadOnlyTargetRules
    {
        public UnrealTargetPlatform Platform;
        public ReadOnlyTargetRules(UnrealTargetPlatform p) { Platform = p; }
    }

    public class RuntimeDependencyList : List<string>
    {
        public void Add(string path, string source) { Add(path + " <- " + source); }
    }

    public class ModuleRules
    {
        public enum PCHUsageMode { Default, UseExplicitOrSharedPCHs }
        public ModuleType Type;
        public PCHUsageMode PCHUsage;
        public CppStandardVersion CppStandard;
        public string ModuleDirectory = "/ModuleDirectory";
        public List<string> PublicSystemIncludePaths = new List<string>();
        public List<string> PublicIncludePaths = new List<string>();
        public List<string> PublicDefinitions = new List<string>();
        public List<string> PublicAdditionalLibraries = new List<string>();
        public List<string> PublicSystemLibraries = new List<string>();
        public List<string> PublicDelayLoadDLLs = new List<string>();
        public List<string> PublicDependencyModuleNames = new List<string>();
        public List<string> PrivateDependencyModuleNames = new List<string>();
        public RuntimeDependencyList RuntimeDependencies = new RuntimeDependencyList();
        public ModuleRules(ReadOnlyTargetRules target) { }
    }
}

// Instantiates both module rules for every platform (the branches run, paths are built).
static class BuildRulesCheck
{
    static int Main()
    {
        int n = 0;
        foreach (var p in new[] { UnrealBuildTool.UnrealTargetPlatform.Win64, UnrealBuildTool.UnrealTargetPlatform.Mac,
                                  UnrealBuildTool.UnrealTargetPlatform.Linux, UnrealBuildTool.UnrealTargetPlatform.Android,
                                  UnrealBuildTool.UnrealTargetPlatform.IOS })
        {
            var t = new UnrealBuildTool.ReadOnlyTargetRules(p);
            var lib = new PickcubeLibrary(t);
            var mod = new Pickcube(t);
            if (lib.Type != UnrealBuildTool.ModuleType.External || lib.PublicAdditionalLibraries.Count + lib.PublicDelayLoadDLLs.Count == 0)
            {
                System.Console.Error.WriteLine(p + ": the external module adds no library");
                return 1;
            }
            if (!mod.PrivateDependencyModuleNames.Contains("PickcubeLibrary")) return 1;
            n++;
        }
        System.Console.WriteLine("Build.cs rules instantiated for " + n + " platforms");
        return 0;
    }
}
