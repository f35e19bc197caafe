// The runtime module: the world subsystem that exposes picking and snapping to Blueprints,
// over the PickcubeLibrary external module (the C library and pickcube.h).
using UnrealBuildTool;

public class Pickcube : ModuleRules
{
    public Pickcube(ReadOnlyTargetRules Target) : base(Target)
    {
        PCHUsage = ModuleRules.PCHUsageMode.UseExplicitOrSharedPCHs;
        CppStandard = CppStandardVersion.Cpp17;
        PublicDependencyModuleNames.AddRange(new string[] { "Core", "CoreUObject", "Engine" });
        PrivateDependencyModuleNames.AddRange(new string[] { "Projects", "RenderCore", "PickcubeLibrary" });
    }
}
