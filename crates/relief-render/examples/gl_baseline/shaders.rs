//! The tutorial's shaders, written from its published parameters, and the variants of its
//! march that `--march` measures.

pub const VERTEX_FLOOR: &str = r"#version 330 core
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
layout (location = 2) in vec2 aTexCoords;
out VS_OUT { vec3 FragPos; vec3 Normal; vec2 TexCoords; } vs_out;
uniform mat4 projection;
uniform mat4 view;
void main() {
    vs_out.FragPos = aPos;
    vs_out.Normal = aNormal;
    vs_out.TexCoords = aTexCoords;
    gl_Position = projection * view * vec4(aPos, 1.0);
}";

const FRAGMENT_FLOOR: &str = r"#version 330 core
out vec4 FragColor;
in VS_OUT { vec3 FragPos; vec3 Normal; vec2 TexCoords; } fs_in;
uniform sampler2D floorTexture;
uniform vec3 lightPos;
uniform vec3 viewPos;
uniform bool blinn;
void main() {
    vec3 color = texture(floorTexture, fs_in.TexCoords).rgb;
    vec3 ambient = 0.05 * color;
    vec3 lightDir = normalize(lightPos - fs_in.FragPos);
    vec3 normal = normalize(fs_in.Normal);
    float diff = max(dot(lightDir, normal), 0.0);
    vec3 diffuse = diff * color;
    vec3 viewDir = normalize(viewPos - fs_in.FragPos);
    vec3 reflectDir = reflect(-lightDir, normal);
    float spec = 0.0;
    if (blinn) {
        vec3 halfwayDir = normalize(lightDir + viewDir);
        spec = pow(max(dot(normal, halfwayDir), 0.0), 32.0);
    } else {
        spec = pow(max(dot(viewDir, reflectDir), 0.0), 8.0);
    }
    FragColor = vec4(ambient + diffuse + vec3(0.3) * spec, 1.0);
}";

pub const VERTEX_WALL: &str = r"#version 330 core
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
layout (location = 2) in vec2 aTexCoords;
layout (location = 3) in vec3 aTangent;
layout (location = 4) in vec3 aBitangent;
out VS_OUT {
    vec3 FragPos; vec2 TexCoords;
    vec3 TangentLightPos; vec3 TangentViewPos; vec3 TangentFragPos;
} vs_out;
uniform mat4 projection;
uniform mat4 view;
uniform mat4 model;
uniform vec3 lightPos;
uniform vec3 viewPos;
uniform bool gramSchmidt;
void main() {
    vs_out.FragPos = vec3(model * vec4(aPos, 1.0));
    vs_out.TexCoords = aTexCoords;
    mat3 TBN;
    if (gramSchmidt) {
        mat3 normalMatrix = transpose(inverse(mat3(model)));
        vec3 T = normalize(normalMatrix * aTangent);
        vec3 N = normalize(normalMatrix * aNormal);
        T = normalize(T - dot(T, N) * N);
        TBN = transpose(mat3(T, cross(N, T), N));
    } else {
        vec3 T = normalize(mat3(model) * aTangent);
        vec3 B = normalize(mat3(model) * aBitangent);
        vec3 N = normalize(mat3(model) * aNormal);
        TBN = transpose(mat3(T, B, N));
    }
    vs_out.TangentLightPos = TBN * lightPos;
    vs_out.TangentViewPos = TBN * viewPos;
    vs_out.TangentFragPos = TBN * vs_out.FragPos;
    gl_Position = projection * view * model * vec4(aPos, 1.0);
}";

/// The wall's fragment shader; `PARALLAX` is replaced by the scene's displacement function.
const FRAGMENT_WALL: &str = r"#version 330 core
out vec4 FragColor;
in VS_OUT {
    vec3 FragPos; vec2 TexCoords;
    vec3 TangentLightPos; vec3 TangentViewPos; vec3 TangentFragPos;
} fs_in;
uniform sampler2D diffuseMap;
uniform sampler2D normalMap;
uniform sampler2D depthMap;
uniform float heightScale;
PARALLAX
void main() {
    vec3 viewDir = normalize(fs_in.TangentViewPos - fs_in.TangentFragPos);
    vec2 texCoords = ParallaxMapping(fs_in.TexCoords, viewDir);
    DISCARD
    vec3 normal = texture(normalMap, texCoords).rgb;
    normal = normalize(normal * 2.0 - 1.0);
    vec3 color = texture(diffuseMap, texCoords).rgb;
    vec3 ambient = 0.1 * color;
    vec3 lightDir = normalize(fs_in.TangentLightPos - fs_in.TangentFragPos);
    float diff = max(dot(lightDir, normal), 0.0);
    vec3 diffuse = diff * color;
    vec3 halfwayDir = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfwayDir), 0.0), 32.0);
    FragColor = vec4(ambient + diffuse + vec3(0.2) * spec, 1.0);
}";

const DISCARD: &str = "if (texCoords.x > 1.0 || texCoords.y > 1.0 || texCoords.x < 0.0 || texCoords.y < 0.0) discard;";

const NO_PARALLAX: &str =
    "vec2 ParallaxMapping(vec2 texCoords, vec3 viewDir) { return texCoords; }";

const PARALLAX: &str = r"vec2 ParallaxMapping(vec2 texCoords, vec3 viewDir) {
    float height = texture(depthMap, texCoords).r;
    return texCoords - viewDir.xy * (height * heightScale);
}";

/// Steep parallax; `POM` is replaced by the occlusion step or by nothing.
const STEEP: &str = r"vec2 ParallaxMapping(vec2 texCoords, vec3 viewDir) {
    const float minLayers = 8.0;
    const float maxLayers = 32.0;
    float numLayers = mix(maxLayers, minLayers, abs(dot(vec3(0.0, 0.0, 1.0), viewDir)));
    float layerDepth = 1.0 / numLayers;
    float currentLayerDepth = 0.0;
    vec2 P = viewDir.xy / viewDir.z * heightScale;
    vec2 deltaTexCoords = P / numLayers;
    vec2 currentTexCoords = texCoords;
    float currentDepthMapValue = texture(depthMap, currentTexCoords).r;
    while (currentLayerDepth < currentDepthMapValue) {
        currentTexCoords -= deltaTexCoords;
        currentDepthMapValue = texture(depthMap, currentTexCoords).r;
        currentLayerDepth += layerDepth;
    }
    POM
    return currentTexCoords;
}";

const POM: &str = r"vec2 prevTexCoords = currentTexCoords + deltaTexCoords;
    float afterDepth = currentDepthMapValue - currentLayerDepth;
    float beforeDepth = texture(depthMap, prevTexCoords).r - currentLayerDepth + layerDepth;
    float weight = afterDepth / (afterDepth - beforeDepth);
    currentTexCoords = prevTexCoords * weight + currentTexCoords * (1.0 - weight);";

#[derive(Clone, Copy, PartialEq)]
pub enum SceneKind {
    /// LearnOpenGL 5.1 with Phong.
    Phong,
    /// LearnOpenGL 5.1.
    Blinn,
    /// LearnOpenGL 5.4.
    Normal,
    /// LearnOpenGL 5.5, basic parallax (no division by V.z).
    Parallax,
    /// Steep parallax.
    Steep,
    /// Parallax occlusion mapping.
    Pom,
}

impl SceneKind {
    pub fn parse(name: &str) -> anyhow::Result<Self> {
        Ok(match name {
            "phong" => Self::Phong,
            "blinn" => Self::Blinn,
            "normal" => Self::Normal,
            "parallax" => Self::Parallax,
            "steep" => Self::Steep,
            "pom" => Self::Pom,
            _ => anyhow::bail!(
                "unknown scene {name:?}: phong, blinn, normal, parallax, steep or pom"
            ),
        })
    }

    /// The fragment shader, its march's fetches in the form `march` names.
    pub fn fragment_source(self, march: March) -> String {
        let (parallax, discard) = match self {
            Self::Phong | Self::Blinn => return FRAGMENT_FLOOR.to_owned(),
            Self::Normal => (NO_PARALLAX.to_owned(), ""),
            Self::Parallax => (PARALLAX.to_owned(), DISCARD),
            Self::Steep => (STEEP.replace("POM", ""), DISCARD),
            Self::Pom => (STEEP.replace("POM", POM), DISCARD),
        };
        let src = FRAGMENT_WALL
            .replace("PARALLAX", &parallax)
            .replace("DISCARD", discard);
        march.apply(src)
    }
}

/// How the march fetches its depths: the tutorial's way, or the forms a careful shader uses
/// instead, to measure what each costs on the same scene (`--march`).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum March {
    /// `texture()` with the hardware's derivatives of the displaced coordinate (the tutorial).
    Implicit,
    /// `textureLod()` at the level of the undisplaced coordinate's footprint.
    Lod,
    /// The same level rounded to a whole one: a single-level fetch.
    WholeLod,
    /// `textureGrad()` with the undisplaced coordinate's derivatives, in the march and in the
    /// final fetches.
    Grad,
}

const LOD: &str = "vec2 gdx = dFdx(texCoords) * vec2(textureSize(depthMap, 0));
    vec2 gdy = dFdy(texCoords) * vec2(textureSize(depthMap, 0));
    float lod = max(0.5 * log2(max(dot(gdx, gdx), dot(gdy, gdy))), 0.0);
    float numLayers";

impl March {
    pub fn parse(name: &str) -> anyhow::Result<Self> {
        Ok(match name {
            "implicit" => Self::Implicit,
            "lod" => Self::Lod,
            "whole-lod" => Self::WholeLod,
            "grad" => Self::Grad,
            _ => anyhow::bail!("unknown march {name:?}: implicit, lod, whole-lod or grad"),
        })
    }

    fn apply(self, src: String) -> String {
        let fetch = |src: String, with: &str| {
            src.replace(
                "texture(depthMap, currentTexCoords)",
                &format!("{with}(depthMap, currentTexCoords, LEVEL)"),
            )
            .replace(
                "texture(depthMap, prevTexCoords)",
                &format!("{with}(depthMap, prevTexCoords, LEVEL)"),
            )
        };
        match self {
            Self::Implicit => src,
            Self::Lod => {
                fetch(src.replace("float numLayers", LOD), "textureLod").replace("LEVEL", "lod")
            }
            Self::WholeLod => fetch(src.replace("float numLayers", LOD), "textureLod")
                .replace("LEVEL", "floor(lod + 0.5)"),
            Self::Grad => {
                let grad = "dFdx(fs_in.TexCoords), dFdy(fs_in.TexCoords)";
                fetch(src.replace("float numLayers", "vec2 gdx = dFdx(texCoords);\n    vec2 gdy = dFdy(texCoords);\n    float numLayers"), "textureGrad")
                    .replace("LEVEL", "gdx, gdy")
                    .replace("texture(normalMap, texCoords)", &format!("textureGrad(normalMap, texCoords, {grad})"))
                    .replace("texture(diffuseMap, texCoords)", &format!("textureGrad(diffuseMap, texCoords, {grad})"))
            }
        }
    }
}
