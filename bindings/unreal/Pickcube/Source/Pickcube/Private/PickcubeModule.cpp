#include "PickcubeModule.h"

#include "HAL/PlatformProcess.h"
#include "Interfaces/IPluginManager.h"
#include "Misc/Paths.h"

THIRD_PARTY_INCLUDES_START
#include "pickcube.h"
THIRD_PARTY_INCLUDES_END

DEFINE_LOG_CATEGORY_STATIC(LogPickcube, Log, All);

static bool GPickcubeAvailable = false;

void FPickcubeModule::StartupModule()
{
#if defined(PICKCUBE_SHARED_LIBRARY)
    // Delay-loaded (see PickcubeLibrary.Build.cs): load it from the plugin's Binaries folder
    // before the first call.
    const FString BaseDir = IPluginManager::Get().FindPlugin(TEXT("Pickcube"))->GetBaseDir();
#if PLATFORM_WINDOWS
    const FString Path = FPaths::Combine(BaseDir, TEXT("Binaries/ThirdParty/Pickcube/Win64"), TEXT(PICKCUBE_SHARED_LIBRARY));
#else
    const FString Path = FPaths::Combine(BaseDir, TEXT("Binaries/ThirdParty/Pickcube/Mac"), TEXT(PICKCUBE_SHARED_LIBRARY));
#endif
    LibraryHandle = FPlatformProcess::GetDllHandle(*Path);
    if (LibraryHandle == nullptr)
    {
        UE_LOG(LogPickcube, Error, TEXT("pickcube: cannot load %s"), *Path);
        return;
    }
#endif
    const uint32 Version = pickcube_version();
    GPickcubeAvailable = (Version >> 22) == PICKCUBE_VERSION_MAJOR &&
                         pickcube_struct_size(PICKCUBE_STRUCT_HIT) == sizeof(PickcubeHit) &&
                         pickcube_struct_size(PICKCUBE_STRUCT_CURSOR_DESC) == sizeof(PickcubeCursorDesc) &&
                         pickcube_struct_size(PICKCUBE_STRUCT_SNAP_DESC) == sizeof(PickcubeSnapDesc) &&
                         pickcube_struct_size(PICKCUBE_STRUCT_SNAP) == sizeof(PickcubeSnap);
    if (!GPickcubeAvailable)
    {
        UE_LOG(LogPickcube, Error, TEXT("pickcube: the library (version %u) does not match pickcube.h"), Version);
    }
}

void FPickcubeModule::ShutdownModule()
{
    GPickcubeAvailable = false;
    if (LibraryHandle != nullptr)
    {
        FPlatformProcess::FreeDllHandle(LibraryHandle);
        LibraryHandle = nullptr;
    }
}

bool FPickcubeModule::IsAvailable() { return GPickcubeAvailable; }

IMPLEMENT_MODULE(FPickcubeModule, Pickcube)
